# Pure numerics and the interchange formats' text: no files, no logging, no SQLite,
# no sockets. One library per folder; the arrows between them are the only
# dependencies allowed, and `rotary::analysis` is all of them for the layers above.
#
#   text/        CSV reading, numbers to and from text
#   aircraft/    reference geometry, mass cases, test points, coefficients, checks,
#                the coefficient-table CSV                              -> text
#   atmosphere/  the ISA
#   aero/        aerodynamic tables and models: grid tables, build-up models, the
#                GTM database, dataset models, control interpolation   -> aircraft, text
#   buildup/     component build-up increments of configurations       -> aircraft
#   prediction/  the steady-spin predictor, its sensitivity, the recovery
#                verdict                                               -> aircraft, atmosphere, text
#   simulation/  6-DOF time histories, glide trim, spin metrics, test
#                cards                                                 -> aero, prediction, atmosphere
#   trainer/     the spin trainer: phase equations, normal-flight models, the
#                scripted pilot, flights                                -> simulation, atmosphere
add_subdirectory(text)
add_subdirectory(aircraft)
add_subdirectory(atmosphere)
add_subdirectory(aero)
add_subdirectory(buildup)
add_subdirectory(prediction)
add_subdirectory(simulation)
add_subdirectory(trainer)

add_library(rotary_analysis INTERFACE)
add_library(rotary::analysis ALIAS rotary_analysis)
target_link_libraries(rotary_analysis INTERFACE
  rotary::analysis_text rotary::analysis_aircraft rotary::analysis_atmosphere rotary::analysis_aero
  rotary::analysis_buildup rotary::analysis_prediction rotary::analysis_simulation rotary::analysis_trainer)

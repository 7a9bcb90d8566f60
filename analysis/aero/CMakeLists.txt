# Aerodynamic tables and models: multilinear grid tables, build-up models, GTM's
# database, models from stored datasets with control interpolation, forced-oscillation
# tables, the analytic trainer.
rotary_library(analysis_aero
  SOURCES
    aero_envelope.cpp
    analytic_aircraft.cpp
    buildup_model.cpp
    control_interpolation.cpp
    dataset_aero_model.cpp
    grid_table.cpp
    gtm_t2_model.cpp
    oscillation_table.cpp
  PUBLIC rotary::analysis_aircraft rotary::analysis_text Eigen3::Eigen)

# What the numerics know of an aircraft: geometry, mass case, control setting, test
# point, coefficients in body and wind axes, plausibility checks, and the
# coefficient-table CSV of test points.
add_library(rotary_analysis_aircraft
  coefficient_table.cpp
  coefficients.cpp
  validation.cpp)
add_library(rotary::analysis_aircraft ALIAS rotary_analysis_aircraft)
target_include_directories(rotary_analysis_aircraft PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_analysis_aircraft PUBLIC rotary::analysis_text)
rotary_configure_target(rotary_analysis_aircraft)

# Aerodynamic tables and models: multilinear grid tables, build-up models, GTM's
# database, models from stored datasets with control interpolation, forced-oscillation
# tables, the analytic trainer.
add_library(rotary_analysis_aero
  analytic_aircraft.cpp
  buildup_model.cpp
  control_interpolation.cpp
  dataset_aero_model.cpp
  grid_table.cpp
  gtm_t2_model.cpp
  oscillation_table.cpp)
add_library(rotary::analysis_aero ALIAS rotary_analysis_aero)
target_include_directories(rotary_analysis_aero PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_analysis_aero PUBLIC rotary::analysis_aircraft rotary::analysis_text Eigen3::Eigen)
rotary_configure_target(rotary_analysis_aero)

# Pure numerics and the interchange formats' text: no files, no logging, no SQLite.
add_library(rotary_analysis
  analytic_aircraft.cpp
  atmosphere.cpp
  buildup.cpp
  buildup_model.cpp
  coefficients.cpp
  coefficient_table.cpp
  control_interpolation.cpp
  csv_reader.cpp
  dataset_aero_model.cpp
  glide_trim.cpp
  grid_table.cpp
  gtm_t2_model.cpp
  number_text.cpp
  oscillation_table.cpp
  sixdof.cpp
  sixdof_dynamics.cpp
  spin_grid.cpp
  spin_metrics.cpp
  spin_prediction.cpp
  spin_test_card.cpp
  validation.cpp)
add_library(rotary::analysis ALIAS rotary_analysis)
target_include_directories(rotary_analysis PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_analysis PUBLIC Eigen3::Eigen Boost::headers)
rotary_configure_target(rotary_analysis)

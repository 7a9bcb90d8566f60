# 6-DOF spin time histories (Boost.Odeint), glide trim, spin metrics and test cards.
add_library(rotary_analysis_simulation
  glide_trim.cpp
  sixdof.cpp
  sixdof_dynamics.cpp
  spin_metrics.cpp
  spin_test_card.cpp)
add_library(rotary::analysis_simulation ALIAS rotary_analysis_simulation)
target_include_directories(rotary_analysis_simulation PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_analysis_simulation PUBLIC rotary::analysis_aero rotary::analysis_prediction rotary::analysis_atmosphere Eigen3::Eigen Boost::headers)
rotary_configure_target(rotary_analysis_simulation)

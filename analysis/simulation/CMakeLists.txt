# 6-DOF spin time histories (Boost.Odeint), glide trim, spin metrics and test cards.
rotary_library(analysis_simulation
  SOURCES
    envelope_tracker.cpp
    glide_trim.cpp
    sixdof.cpp
    sixdof_dynamics.cpp
    spin_metrics.cpp
    spin_test_card.cpp
  PUBLIC rotary::analysis_aero rotary::analysis_prediction rotary::analysis_atmosphere Eigen3::Eigen
    Boost::headers)

# The spin trainer (issue 16, seed 001): phase equations, the small jet model and the
# 6-DOF for normal flight, the scripted pilot, whole flights.
rotary_library(analysis_trainer
  SOURCES
    jet_flight_model.cpp
    recovery_phase.cpp
    sixdof_normal_flight.cpp
    spin_phases.cpp
    trainer_acceptance.cpp
    trainer_fit.cpp
    trainer_flight.cpp
    trainer_model.cpp
    trainer_parameters.cpp
  PUBLIC rotary::analysis_simulation rotary::analysis_atmosphere Boost::headers)

# Spin trainers as a service (issue 16): parameter sets and cards as JSON, stored
# trainers, trainer flights as simulations, acceptance runs, trainers generated from
# an aircraft's 6-DOF.
rotary_library(trainers
  SOURCES
    trainer_card_json.cpp
    trainer_json.cpp
  PUBLIC rotary::analysis rotary::simulations rotary::store rotary::json Boost::json)

# Spin trainers as a service (issue 16): parameter sets and cards as JSON, stored
# trainers, trainer flights as simulations, acceptance runs, trainers generated from
# an aircraft's 6-DOF.
rotary_library(trainers
  SOURCES
    generation_plan.cpp
    trainer_card_json.cpp
    trainer_flight_request.cpp
    trainer_generation.cpp
    trainer_json.cpp
    trainer_service.cpp
    session_peer.cpp
    session_record.cpp
    session_service.cpp
    trainer_session.cpp
  PUBLIC rotary::analysis rotary::simulations rotary::store rotary::events rotary::json Boost::json spdlog::spdlog)

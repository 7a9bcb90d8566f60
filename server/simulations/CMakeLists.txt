# 6-DOF simulations as a service: requests checked and made ready to run (the
# aircraft's aerodynamics: GTM's database or its stored datasets), the worker pool,
# the stored history and its exports, the spin metrics kept with each simulation.
rotary_library(simulations
  SOURCES
    aero_request.cpp
    card_json.cpp
    gtm_t2_aero.cpp
    history_codec.cpp
    metrics_json.cpp
    simulation_request.cpp
    simulation_service.cpp
  PUBLIC rotary::analysis rotary::gtm_data rotary::store rotary::runs rotary::events rotary::json Boost::json
    spdlog::spdlog)

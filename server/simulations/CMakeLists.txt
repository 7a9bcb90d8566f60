# 6-DOF simulations as a service: requests checked and made ready to run (the
# aircraft's aerodynamics: GTM's database or its stored datasets), the worker pool,
# the stored history and its exports, the spin metrics kept with each simulation.
add_library(rotary_simulations
  aero_request.cpp
  card_json.cpp
  gtm_t2_aero.cpp
  history_codec.cpp
  metrics_json.cpp
  simulation_request.cpp
  simulation_service.cpp)
add_library(rotary::simulations ALIAS rotary_simulations)
target_include_directories(rotary_simulations PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_simulations
  PUBLIC rotary::analysis rotary::gtm_data rotary::store rotary::runs rotary::events rotary::json Boost::json spdlog::spdlog)
rotary_configure_target(rotary_simulations)

# 6-DOF simulations as a service: the worker pool, the stored history and its
# exports, the spin metrics kept with each simulation.
add_library(rotary_simulations
  history_codec.cpp
  metrics_json.cpp
  simulation_service.cpp)
add_library(rotary::simulations ALIAS rotary_simulations)
target_include_directories(rotary_simulations PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_simulations
  PUBLIC rotary::analysis rotary::gtm_data rotary::store rotary::events rotary::json_text Boost::json spdlog::spdlog)
rotary_configure_target(rotary_simulations)

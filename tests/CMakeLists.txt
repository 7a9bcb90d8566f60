find_package(GTest REQUIRED)
include(GoogleTest)

# One unit-test executable per layer, named after the folder its tests are in.
function(rotary_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rotary_configure_test_target(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# Numerics and formats: no I/O beyond reading the committed data files.
rotary_unit_test(rotary_analysis_tests
  SOURCES
    unit/analysis/test_buildup.cpp
    unit/analysis/test_coefficient_table.cpp
    unit/analysis/test_coefficients.cpp
    unit/analysis/test_control_interpolation.cpp
    unit/analysis/test_csv_reader.cpp
    unit/analysis/test_dataset_aero_model.cpp
    unit/analysis/test_envelope.cpp
    unit/analysis/test_grid_and_buildup.cpp
    unit/analysis/test_recovery.cpp
    unit/analysis/test_sensitivity.cpp
    unit/analysis/test_sixdof.cpp
    unit/analysis/test_sixdof_gtm.cpp
    unit/analysis/test_sixdof_spin.cpp
    unit/analysis/test_spin_metrics.cpp
    unit/analysis/test_spin_prediction.cpp
    unit/analysis/test_spin_test_card.cpp
    unit/analysis/test_validation.cpp
  LIBRARIES rotary::analysis)

# The rig, the wire protocol and the reduction.
rotary_unit_test(rotary_acquisition_tests
  SOURCES
    unit/acquisition/test_protocol.cpp
    unit/acquisition/test_rig_auth.cpp
    unit/acquisition/test_rig_reduction.cpp
  LIBRARIES rotary::acquisition)

# JSON input and output.
rotary_unit_test(rotary_json_tests
  SOURCES unit/json/test_field_reader.cpp
  LIBRARIES rotary::json)

# SQLite: the wrappers, migrations, repositories, the writer and the readers.
rotary_unit_test(rotary_store_tests
  SOURCES
    unit/store/test_sqlite_migrations.cpp
    unit/store/test_store.cpp
    unit/store/test_trainer_session_repository.cpp
  LIBRARIES rotary::store SQLite::SQLite3)

# Runs: event hub, ingest of rig streams, admission, the run manager on an
# in-memory store, predictions and their JSON.
rotary_unit_test(rotary_runs_tests
  SOURCES
    unit/runs/test_admission.cpp
    unit/runs/test_event_hub.cpp
    unit/runs/test_ingest_session.cpp
    unit/runs/test_ingest_session_auth.cpp
    unit/runs/test_point_cache.cpp
    unit/runs/test_prediction_json.cpp
    unit/runs/test_run_manager.cpp
  LIBRARIES rotary::runs)

# Simulations as a service: requests made ready, cards, histories, the worker pool.
rotary_unit_test(rotary_simulations_tests
  SOURCES
    unit/simulations/test_card_json.cpp
    unit/simulations/test_simulation_service.cpp
  LIBRARIES rotary::simulations)

# Spin trainers: the phase equations, flights, parameter sets and cards, acceptance.
rotary_unit_test(rotary_trainers_tests
  SOURCES
    unit/trainers/test_jet_flight_model.cpp
    unit/trainers/test_ta4j_acceptance.cpp
    unit/trainers/test_trainer_json.cpp
    unit/trainers/test_trainer_model.cpp
    unit/trainers/test_trainer_recovery.cpp
    unit/trainers/test_session_peer.cpp
    unit/trainers/test_session_record.cpp
    unit/trainers/test_trainer_session.cpp
  LIBRARIES rotary::trainers)

# Request handling through the router, no sockets.
rotary_unit_test(rotary_api_tests
  SOURCES
    unit/api/test_auth.cpp
    unit/api/test_buildup_export.cpp
    unit/api/test_handlers.cpp
    unit/api/test_hardening_routes.cpp
    unit/api/test_oscillation_routes.cpp
    unit/api/test_prediction_routes.cpp
    unit/api/test_route_table.cpp
    unit/api/test_run_handlers.cpp
    unit/api/test_simulation_routes.cpp
    unit/api/test_url.cpp
    unit/api/test_web_routes.cpp
  LIBRARIES rotary::api)

# The socket front ends on loopback: the shared listener, HTTP sessions, rig connections.
rotary_unit_test(rotary_net_tests
  SOURCES
    unit/net/test_http_server.cpp
    unit/net/test_acquisition_server.cpp
  LIBRARIES rotary::net)

# rotaryd's options and data directory.
rotary_unit_test(rotary_daemon_tests
  SOURCES unit/daemon/test_options.cpp
  LIBRARIES rotary::daemon)

# Shared by the integration tests and benchmarks: rotaryd as a child process.
add_library(rotary_test_support STATIC support/daemon_process.cpp)
target_include_directories(rotary_test_support PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(rotary_test_support PUBLIC
  ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ROTARYD_PATH="$<TARGET_FILE:rotaryd>")
target_link_libraries(rotary_test_support PUBLIC Boost::json)
rotary_configure_test_target(rotary_test_support)
add_dependencies(rotary_test_support rotaryd)

# The real daemon over real sockets.
add_executable(rotary_integration_tests
  integration/test_bad_inputs.cpp
  integration/test_crash_safety.cpp
  integration/test_daemon_api.cpp
  integration/test_runs.cpp
  integration/test_storage.cpp
  # Trainer sessions, in this order: the restarts (in ..._instructor.cpp) are the last
  # of the TrainerSessionTest suite, which shares one daemon.
  integration/test_trainer_session_tickets.cpp
  integration/test_trainer_session_flight.cpp
  integration/test_trainer_session_instructor.cpp
  # These two share trainer_service_fixture.hpp, whose helpers are not all inline: they
  # link only while the two are in one unity batch (8 files), so they stay last.
  integration/test_trainer_generation.cpp
  integration/test_trainers.cpp)
# rotary::asio: Beast's WebSocket client (the test_trainer_session_*.cpp files), its
# implementation compiled once there (separate compilation).
target_link_libraries(rotary_integration_tests PRIVATE
  rotary_test_support rotary::client rotary::asio rotary::acquisition rotary::analysis rotary::store
  GTest::gtest_main)
target_compile_definitions(rotary_integration_tests PRIVATE ROTARY_RIG_SIM_PATH="$<TARGET_FILE:rotary-rig-sim>"
  ROTARYCTL_PATH="$<TARGET_FILE:rotaryctl>")
add_dependencies(rotary_integration_tests rotary-rig-sim rotaryctl)
rotary_configure_test_target(rotary_integration_tests)
gtest_discover_tests(rotary_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 300)

if(ROTARY_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

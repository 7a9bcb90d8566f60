find_package(GTest REQUIRED)
include(GoogleTest)

# Numerics and formats: no I/O beyond reading the committed data files.
add_executable(rotary_analysis_tests
  unit/analysis/test_buildup.cpp
  unit/analysis/test_coefficient_table.cpp
  unit/analysis/test_coefficients.cpp
  unit/analysis/test_control_interpolation.cpp
  unit/analysis/test_csv_reader.cpp
  unit/analysis/test_dataset_aero_model.cpp
  unit/analysis/test_grid_and_buildup.cpp
  unit/analysis/test_sixdof.cpp
  unit/analysis/test_sixdof_gtm.cpp
  unit/analysis/test_sixdof_spin.cpp
  unit/analysis/test_spin_metrics.cpp
  unit/analysis/test_spin_prediction.cpp
  unit/analysis/test_spin_test_card.cpp
  unit/analysis/test_validation.cpp)
target_link_libraries(rotary_analysis_tests PRIVATE rotary::analysis GTest::gtest_main)
target_compile_definitions(rotary_analysis_tests PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rotary_configure_test_target(rotary_analysis_tests)
gtest_discover_tests(rotary_analysis_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Storage, request handling through the router (no sockets), options.
add_executable(rotary_server_tests
  unit/server/test_auth.cpp
  unit/server/test_buildup_export.cpp
  unit/server/test_card_json.cpp
  unit/server/test_handlers.cpp
  unit/server/test_options.cpp
  unit/server/test_oscillation_routes.cpp
  unit/server/test_prediction_routes.cpp
  unit/server/test_route_table.cpp
  unit/server/test_run_handlers.cpp
  unit/server/test_simulation_routes.cpp
  unit/server/test_sqlite_migrations.cpp
  unit/server/test_store.cpp
  unit/server/test_url_json.cpp
  unit/server/test_web_routes.cpp)
target_link_libraries(rotary_server_tests PRIVATE rotary::api rotary::daemon SQLite::SQLite3 GTest::gtest_main)
target_compile_definitions(rotary_server_tests PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rotary_configure_test_target(rotary_server_tests)
gtest_discover_tests(rotary_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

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
  integration/test_runs.cpp)
target_link_libraries(rotary_integration_tests PRIVATE
  rotary_test_support rotary::client rotary::acquisition rotary::analysis rotary::store GTest::gtest_main)
target_compile_definitions(rotary_integration_tests PRIVATE ROTARY_RIG_SIM_PATH="$<TARGET_FILE:rotary-rig-sim>")
add_dependencies(rotary_integration_tests rotary-rig-sim)
rotary_configure_test_target(rotary_integration_tests)
gtest_discover_tests(rotary_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 300)

if(ROTARY_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The rig, the wire protocol and the reduction.
add_executable(rotary_acquisition_tests
  unit/acquisition/test_protocol.cpp
  unit/acquisition/test_rig_reduction.cpp)
target_link_libraries(rotary_acquisition_tests PRIVATE rotary::acquisition GTest::gtest_main)
target_compile_definitions(rotary_acquisition_tests PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rotary_configure_test_target(rotary_acquisition_tests)
gtest_discover_tests(rotary_acquisition_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Runs: event hub, ingest of rig streams, the run manager on an in-memory store.
add_executable(rotary_runs_tests
  unit/runs/test_event_hub.cpp
  unit/runs/test_prediction_json.cpp
  unit/runs/test_ingest_session.cpp
  unit/runs/test_point_cache.cpp
  unit/runs/test_run_manager.cpp)
target_link_libraries(rotary_runs_tests PRIVATE rotary::runs GTest::gtest_main)
rotary_configure_test_target(rotary_runs_tests)
gtest_discover_tests(rotary_runs_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

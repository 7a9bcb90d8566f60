find_package(GTest REQUIRED)
include(GoogleTest)

# Numerics and formats: no I/O beyond reading the committed data files.
add_executable(rotary_analysis_tests
  unit/analysis/test_coefficient_table.cpp
  unit/analysis/test_coefficients.cpp
  unit/analysis/test_csv_reader.cpp
  unit/analysis/test_validation.cpp)
target_link_libraries(rotary_analysis_tests PRIVATE rotary::analysis GTest::gtest_main)
target_compile_definitions(rotary_analysis_tests PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rotary_configure_test_target(rotary_analysis_tests)
gtest_discover_tests(rotary_analysis_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Storage, request handling through the router (no sockets), options.
add_executable(rotary_server_tests
  unit/server/test_auth.cpp
  unit/server/test_handlers.cpp
  unit/server/test_options.cpp
  unit/server/test_route_table.cpp
  unit/server/test_sqlite_migrations.cpp
  unit/server/test_store.cpp
  unit/server/test_url_json.cpp)
target_link_libraries(rotary_server_tests PRIVATE rotary::api rotary::daemon SQLite::SQLite3 GTest::gtest_main)
target_compile_definitions(rotary_server_tests PRIVATE ROTARY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rotary_configure_test_target(rotary_server_tests)
gtest_discover_tests(rotary_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# SQLite storage: RAII wrappers, migrations, the writer thread and reader pool, and
# the repositories. Nothing here knows about HTTP.
add_library(rotary_store
  aircraft_repository.cpp
  buildup_cursor.cpp
  dataset_repository.cpp
  migrations.cpp
  oscillation_repository.cpp
  run_enums.cpp
  run_repository.cpp
  simulation_repository.cpp
  sqlite.cpp
  store.cpp
  test_point_columns.cpp
  token_repository.cpp)
add_library(rotary::store ALIAS rotary_store)
target_include_directories(rotary_store PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_store PUBLIC rotary::analysis rotary::schema SQLite::SQLite3 Threads::Threads)
rotary_configure_target(rotary_store)

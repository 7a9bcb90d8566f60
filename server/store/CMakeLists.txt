# SQLite storage: RAII wrappers, migrations, the writer thread and reader pool, and
# the repositories. Nothing here knows about HTTP.
rotary_library(store
  SOURCES
    aircraft_repository.cpp
    buildup_cursor.cpp
    dataset_repository.cpp
    idempotency_repository.cpp
    maintenance.cpp
    migrations.cpp
    oscillation_repository.cpp
    run_enums.cpp
    run_repository.cpp
    simulation_repository.cpp
    sqlite.cpp
    store.cpp
    test_point_columns.cpp
    token_repository.cpp
    trainer_repository.cpp
    trainer_session_repository.cpp
  PUBLIC rotary::analysis rotary::schema SQLite::SQLite3 Threads::Threads)

# Migrations are listed explicitly (no GLOB): adding one is a reviewed change.
rotary_embed_files(rotary_schema
  NAMESPACE rotary::schema
  FUNCTION migration_files
  FILES
    0001_init.sql
    0002_acquisition.sql
    0003_prediction.sql
    0004_dataset_revision.sql
    0005_simulation.sql
    0006_oscillation_table.sql
    0007_simulation_cancel.sql
    0008_run_point_time.sql
    0009_rig_secret.sql
    0010_idempotency_key.sql
    0011_trainer.sql
    0012_trainer_session.sql)
add_library(rotary::schema ALIAS rotary_schema)

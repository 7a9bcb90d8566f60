-- Rotary schema, version 7: a simulation can be cancelled (issue 14): its state is
-- then 'cancelled', with the history integrated up to the cancel kept. SQLite cannot
-- change a CHECK constraint in place, so the table is rebuilt with the same columns.
CREATE TABLE simulation_v7 (
  id            INTEGER PRIMARY KEY,
  aircraft_id   INTEGER NOT NULL REFERENCES aircraft(id) ON DELETE CASCADE,
  state         TEXT    NOT NULL CHECK (state IN ('queued', 'running', 'completed', 'failed', 'cancelled')),
  request_json  TEXT    NOT NULL,
  metrics_json  TEXT,
  error         TEXT,
  history_rows  INTEGER NOT NULL DEFAULT 0,
  history       BLOB,
  token_id      INTEGER,
  created_at    TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  started_at    TEXT,
  finished_at   TEXT
);
INSERT INTO simulation_v7 (id, aircraft_id, state, request_json, metrics_json, error, history_rows, history,
                           token_id, created_at, started_at, finished_at)
  SELECT id, aircraft_id, state, request_json, metrics_json, error, history_rows, history, token_id, created_at,
         started_at, finished_at
  FROM simulation;
DROP TABLE simulation;
ALTER TABLE simulation_v7 RENAME TO simulation;
CREATE INDEX simulation_by_state ON simulation(state);

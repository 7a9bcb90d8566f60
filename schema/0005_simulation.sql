-- Rotary schema, version 5: 6-DOF simulations (issue 5). The request is kept as
-- sent, so that one still queued when rotaryd stopped is run again at start; the
-- time history as packed doubles (little-endian, history_columns of the service).
CREATE TABLE simulation (
  id            INTEGER PRIMARY KEY,
  aircraft_id   INTEGER NOT NULL REFERENCES aircraft(id) ON DELETE CASCADE,
  state         TEXT    NOT NULL CHECK (state IN ('queued', 'running', 'completed', 'failed')),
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
CREATE INDEX simulation_by_state ON simulation(state);

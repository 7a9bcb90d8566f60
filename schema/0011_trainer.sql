-- Rotary schema, version 11: spin trainers (issue 16). A trainer is a parameter set
-- (docs/TRAINER.md), with the aircraft whose 6-DOF flies its normal flight when it
-- was generated from data, and then its provenance (the simulations it was fitted
-- to, the fit's residuals) and the acceptance card written for it. A trainer job is
-- one generation: its simulations, state and result. A simulation may now be a
-- trainer flight: of a trainer (trainer_id), with no aircraft when the trainer has
-- none (the TA-4J); SQLite cannot relax a NOT NULL in place, so the table is rebuilt.
CREATE TABLE trainer (
  id               INTEGER PRIMARY KEY,
  name             TEXT    NOT NULL,
  aircraft_id      INTEGER REFERENCES aircraft(id) ON DELETE CASCADE,
  parameters_json  TEXT    NOT NULL,
  provenance_json  TEXT,
  card_json        TEXT,
  token_id         INTEGER,
  created_at       TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE trainer_job (
  id               INTEGER PRIMARY KEY,
  aircraft_id      INTEGER NOT NULL REFERENCES aircraft(id) ON DELETE CASCADE,
  state            TEXT    NOT NULL CHECK (state IN ('queued', 'running', 'completed', 'failed')),
  request_json     TEXT    NOT NULL,
  simulations_json TEXT,
  trainer_id       INTEGER REFERENCES trainer(id) ON DELETE SET NULL,
  error            TEXT,
  token_id         INTEGER,
  created_at       TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  finished_at      TEXT
);

CREATE TABLE simulation_v11 (
  id            INTEGER PRIMARY KEY,
  aircraft_id   INTEGER REFERENCES aircraft(id) ON DELETE CASCADE,
  trainer_id    INTEGER REFERENCES trainer(id) ON DELETE CASCADE,
  state         TEXT    NOT NULL CHECK (state IN ('queued', 'running', 'completed', 'failed', 'cancelled')),
  request_json  TEXT    NOT NULL,
  metrics_json  TEXT,
  error         TEXT,
  history_rows  INTEGER NOT NULL DEFAULT 0,
  history       BLOB,
  token_id      INTEGER,
  created_at    TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  started_at    TEXT,
  finished_at   TEXT,
  CHECK (aircraft_id IS NOT NULL OR trainer_id IS NOT NULL)
);
INSERT INTO simulation_v11 (id, aircraft_id, state, request_json, metrics_json, error, history_rows, history,
                            token_id, created_at, started_at, finished_at)
  SELECT id, aircraft_id, state, request_json, metrics_json, error, history_rows, history, token_id, created_at,
         started_at, finished_at
  FROM simulation;
DROP TABLE simulation;
ALTER TABLE simulation_v11 RENAME TO simulation;
CREATE INDEX simulation_by_state ON simulation(state);

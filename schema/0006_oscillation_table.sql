-- Rotary schema, version 6: imported forced-oscillation tables (issue 5), the
-- dynamic derivatives that a 6-DOF flying on stored rotary-balance datasets adds.
-- The CSV is kept as it was imported, so what a simulation flew can be read back as
-- it was given; the other columns are what the import found in it.
CREATE TABLE oscillation_table (
  id           INTEGER PRIMARY KEY,
  aircraft_id  INTEGER NOT NULL REFERENCES aircraft(id) ON DELETE CASCADE,
  name         TEXT    NOT NULL,
  rate         TEXT    NOT NULL CHECK (rate IN ('p_hat', 'q_hat', 'r_hat')),
  outputs      TEXT    NOT NULL,  -- the increment columns, e.g. 'dCY,dCl,dCn'
  alpha_count  INTEGER NOT NULL,
  rate_count   INTEGER NOT NULL,
  csv          TEXT    NOT NULL,
  token_id     INTEGER,
  created_at   TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  UNIQUE (aircraft_id, name)
);

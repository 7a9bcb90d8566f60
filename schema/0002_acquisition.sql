-- Rotary schema, version 2: rigs, runs, their points with raw sample blocks, and
-- the link from a measured test point to the run point it was reduced from.

-- Model-scale geometry of a configuration (JSON; NULL: defaults from the aircraft).
ALTER TABLE configuration ADD COLUMN model_json TEXT;

-- A rig and its balance calibration (JSON: interactions and second-order terms).
CREATE TABLE rig (
  id                TEXT    PRIMARY KEY CHECK (length(id) BETWEEN 1 AND 64),
  calibration_json  TEXT    NOT NULL,
  saturation_mv_v   REAL    NOT NULL CHECK (saturation_mv_v > 0),
  updated_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE run (
  id                INTEGER PRIMARY KEY,
  configuration_id  INTEGER NOT NULL REFERENCES configuration(id) ON DELETE CASCADE,
  kind              TEXT    NOT NULL CHECK (kind IN ('wind_on', 'tare')),
  state             TEXT    NOT NULL CHECK (state IN ('queued', 'running', 'completed', 'aborted', 'interrupted', 'failed')),
  source            TEXT    NOT NULL CHECK (source IN ('simulated', 'external')),
  rig               TEXT    NOT NULL,
  de_deg            REAL    NOT NULL,
  da_deg            REAL    NOT NULL,
  dr_deg            REAL    NOT NULL,
  spec_json         TEXT    NOT NULL,               -- the validated request, as stored
  points_total      INTEGER NOT NULL,               -- with the zero point
  points_done       INTEGER NOT NULL DEFAULT 0,
  dataset_id        INTEGER REFERENCES dataset(id), -- wind-on runs
  token_id          INTEGER,                        -- who started it
  message           TEXT    NOT NULL DEFAULT '',
  created_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  started_at        TEXT,
  finished_at       TEXT
);
CREATE INDEX run_by_state ON run(state);
CREATE INDEX run_by_configuration ON run(configuration_id);

-- A reduced point of a run: point 0 is the zero point, then the matrix.
CREATE TABLE run_point (
  id                INTEGER PRIMARY KEY,
  run_id            INTEGER NOT NULL REFERENCES run(id) ON DELETE CASCADE,
  seq               INTEGER NOT NULL,
  kind              TEXT    NOT NULL CHECK (kind IN ('zero', 'wind_on', 'tare')),
  alpha_deg         REAL    NOT NULL,
  beta_deg          REAL    NOT NULL,
  omega_b_2v        REAL    NOT NULL,
  omega_rad_s       REAL    NOT NULL,
  flags             INTEGER NOT NULL DEFAULT 0,
  slices            INTEGER NOT NULL,               -- revolutions (or static slices) used
  samples           INTEGER NOT NULL,
  q_pa              REAL    NOT NULL,
  velocity_m_s      REAL    NOT NULL,
  bridges_json      TEXT    NOT NULL,               -- mean bridge outputs [mV/V]
  loads_json        TEXT    NOT NULL,               -- loads at the balance centre [N, N·m], before tare
  load_uncertainty_json TEXT NOT NULL,
  test_point_id     INTEGER REFERENCES test_point(id) ON DELETE SET NULL,
  stored_at         TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  UNIQUE (run_id, seq)
);

-- The raw stream of a point, kept so that it can be reduced again.
CREATE TABLE raw_block (
  run_point_id      INTEGER NOT NULL REFERENCES run_point(id) ON DELETE CASCADE,
  block             INTEGER NOT NULL,
  t0_s              REAL    NOT NULL,
  samples           INTEGER NOT NULL,
  data              BLOB    NOT NULL,               -- samples × 8 float32, as on the wire
  PRIMARY KEY (run_point_id, block)
) WITHOUT ROWID;

CREATE TABLE raw_tunnel (
  run_point_id      INTEGER PRIMARY KEY REFERENCES run_point(id) ON DELETE CASCADE,
  records           INTEGER NOT NULL,
  data              BLOB    NOT NULL                -- records × 5 float64: t, q, V, ρ, T
);

ALTER TABLE test_point ADD COLUMN run_point_id INTEGER REFERENCES run_point(id) ON DELETE SET NULL;

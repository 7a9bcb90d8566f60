-- Rotary schema, version 1: aircraft, mass cases, configurations, datasets, test
-- points, API tokens, audit log. Later migrations add runs, raw blocks, predictions.
-- Times are UTC ISO-8601 text with milliseconds. SQLite column names are case
-- insensitive, so Cl/CL and Cm... are spelled out (c_roll, c_lift, ...).

CREATE TABLE aircraft (
  id                INTEGER PRIMARY KEY,
  name              TEXT    NOT NULL CHECK (length(name) BETWEEN 1 AND 200),
  span_m            REAL    NOT NULL CHECK (span_m > 0),
  area_m2           REAL    NOT NULL CHECK (area_m2 > 0),
  chord_m           REAL    NOT NULL CHECK (chord_m > 0),
  mrc_x_frac_chord  REAL    NOT NULL,
  created_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE mass_case (
  id                INTEGER PRIMARY KEY,
  aircraft_id       INTEGER NOT NULL REFERENCES aircraft(id) ON DELETE CASCADE,
  name              TEXT    NOT NULL CHECK (length(name) BETWEEN 1 AND 200),
  mass_kg           REAL    NOT NULL CHECK (mass_kg > 0),
  ixx_kg_m2         REAL    NOT NULL CHECK (ixx_kg_m2 > 0),
  iyy_kg_m2         REAL    NOT NULL CHECK (iyy_kg_m2 > 0),
  izz_kg_m2         REAL    NOT NULL CHECK (izz_kg_m2 > 0),
  ixz_kg_m2         REAL    NOT NULL DEFAULT 0,
  cg_x_frac_chord   REAL    NOT NULL,
  altitude_m        REAL    NOT NULL,
  updated_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX mass_case_by_aircraft ON mass_case(aircraft_id);

-- A configuration is one build-up state of the model (B, BW, BWH, BWHV, ...).
CREATE TABLE configuration (
  id                INTEGER PRIMARY KEY,
  aircraft_id       INTEGER NOT NULL REFERENCES aircraft(id) ON DELETE CASCADE,
  name              TEXT    NOT NULL CHECK (length(name) BETWEEN 1 AND 100),
  components        TEXT    NOT NULL DEFAULT '',    -- comma-separated component codes: B,W,H,V
  created_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  UNIQUE (aircraft_id, name)
);

-- A dataset is the points of one configuration at one control setting, however they
-- came: imports and wind-on runs at that setting add to the same dataset.
CREATE TABLE dataset (
  id                INTEGER PRIMARY KEY,
  configuration_id  INTEGER NOT NULL REFERENCES configuration(id) ON DELETE CASCADE,
  de_deg            REAL    NOT NULL DEFAULT 0,
  da_deg            REAL    NOT NULL DEFAULT 0,
  dr_deg            REAL    NOT NULL DEFAULT 0,
  source            TEXT    NOT NULL,               -- what created it: 'import' or 'run'
  label             TEXT    NOT NULL DEFAULT '',
  -- Kept by the one code path that adds or removes points, so that reading a
  -- dataset does not count thousands of rows.
  point_count       INTEGER NOT NULL DEFAULT 0 CHECK (point_count >= 0),
  created_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  UNIQUE (configuration_id, de_deg, da_deg, dr_deg)
);

-- One coefficient-table import: its points may go to several datasets.
CREATE TABLE import_batch (
  id                INTEGER PRIMARY KEY,
  aircraft_id       INTEGER NOT NULL REFERENCES aircraft(id) ON DELETE CASCADE,
  label             TEXT    NOT NULL DEFAULT '',
  rows              INTEGER NOT NULL,
  token_id          INTEGER,
  created_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX import_batch_by_aircraft ON import_batch(aircraft_id);

CREATE TABLE test_point (
  id                INTEGER PRIMARY KEY,
  dataset_id        INTEGER NOT NULL REFERENCES dataset(id) ON DELETE CASCADE,
  seq               INTEGER NOT NULL,               -- order within the dataset
  alpha_deg         REAL    NOT NULL CHECK (alpha_deg BETWEEN -180 AND 180),
  beta_deg          REAL    NOT NULL CHECK (beta_deg BETWEEN -90 AND 90),
  omega_b_2v        REAL    NOT NULL CHECK (abs(omega_b_2v) <= 2),
  de_deg            REAL    NOT NULL,
  da_deg            REAL    NOT NULL,
  dr_deg            REAL    NOT NULL,
  cx                REAL    NOT NULL,
  cy                REAL    NOT NULL,
  cz                REAL    NOT NULL,
  c_roll            REAL    NOT NULL,               -- Cl
  c_pitch           REAL    NOT NULL,               -- Cm
  c_yaw             REAL    NOT NULL,               -- Cn
  c_lift            REAL    NOT NULL,               -- CL
  c_drag            REAL    NOT NULL,               -- CD
  u_cx              REAL,                           -- standard uncertainties (1 sigma), if known
  u_cy              REAL,
  u_cz              REAL,
  u_c_roll          REAL,
  u_c_pitch         REAL,
  u_c_yaw           REAL,
  flags             INTEGER NOT NULL DEFAULT 0,     -- reduction flags (acquisition/reduction.hpp)
  import_id         INTEGER REFERENCES import_batch(id) ON DELETE SET NULL,
  source            TEXT    NOT NULL,               -- 'import <id>, line <n>' or 'run <id>, point <n>'
  measured_at       TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  UNIQUE (dataset_id, seq)
);

CREATE TABLE api_token (
  id                INTEGER PRIMARY KEY,
  name              TEXT    NOT NULL,
  role              TEXT    NOT NULL CHECK (role IN ('admin', 'operator', 'engineer')),
  sha256_hex        TEXT    NOT NULL UNIQUE CHECK (length(sha256_hex) = 64),
  created_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  revoked_at        TEXT
);

CREATE TABLE audit_log (
  id                INTEGER PRIMARY KEY,
  at                TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  token_id          INTEGER,                        -- NULL for the daemon itself
  role              TEXT,
  action            TEXT    NOT NULL,               -- e.g. 'aircraft.create'
  target            TEXT    NOT NULL DEFAULT '',    -- e.g. 'aircraft/3'
  detail            TEXT    NOT NULL DEFAULT '{}'   -- JSON
);
CREATE INDEX audit_log_by_time ON audit_log(at);

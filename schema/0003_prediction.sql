-- Rotary schema, version 3: the latest steady-spin prediction of each dataset for
-- each mass case of its aircraft, recomputed as points arrive.
CREATE TABLE prediction (
  dataset_id    INTEGER NOT NULL REFERENCES dataset(id) ON DELETE CASCADE,
  mass_case_id  INTEGER NOT NULL REFERENCES mass_case(id) ON DELETE CASCADE,
  points_used   INTEGER NOT NULL,   -- distinct (α, β, Ω̄) the prediction saw
  result_json   TEXT    NOT NULL,   -- {"modes": [...], "curves": {...}, ...}
  computed_at   TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  PRIMARY KEY (dataset_id, mass_case_id)
) WITHOUT ROWID;

-- Rotary schema, version 4: a dataset's revision, raised whenever a stored point is
-- changed in place (a run reduced again), so that a reader holding the points it read
-- (the live predictor) knows whether reading only the points added since is enough.
ALTER TABLE dataset ADD COLUMN revision INTEGER NOT NULL DEFAULT 0;

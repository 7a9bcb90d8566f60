-- Rotary schema, version 8: when each run point was measured, on the rig's clock
-- (seconds since the run started, to the middle of the point's window), so that the
-- zeros' drift can be interpolated between a run's opening and closing zero points
-- (issue 14). NULL for points stored before, or from a rig that does not say.
ALTER TABLE run_point ADD COLUMN t_run_s REAL;

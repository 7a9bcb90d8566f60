-- Rotary schema, version 9: rigs authenticate (issue 15). A registered rig has the
-- stored key of its secret (SHA-256 of the client key, acquisition/rig_auth.hpp;
-- the secret itself is shown once, when an admin registers the rig, and never
-- stored). A rig without one cannot stream.
ALTER TABLE rig ADD COLUMN secret_stored_key TEXT CHECK (secret_stored_key IS NULL OR length(secret_stored_key) = 64);
ALTER TABLE rig ADD COLUMN secret_set_at TEXT;

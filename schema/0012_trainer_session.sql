-- Rotary schema, version 12: flying the trainer (issue 17). A trainer card is an
-- acceptance card kept with its trainer, so the cockpit page can offer its items to
-- practise. A trainer session is one real-time flight: who flew it, how it was set
-- up (setup_json: seed, loading, start, card item, frame rate), how it ended, the
-- simulation it was kept as and the card item's verdict. A session that was live
-- when the daemon stopped is ended as 'shutdown' at the next start.
CREATE TABLE trainer_card (
  id          INTEGER PRIMARY KEY,
  trainer_id  INTEGER NOT NULL REFERENCES trainer(id) ON DELETE CASCADE,
  name        TEXT    NOT NULL,
  card_json   TEXT    NOT NULL,
  token_id    INTEGER,
  created_at  TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX trainer_card_by_trainer ON trainer_card(trainer_id);

CREATE TABLE trainer_session (
  id             INTEGER PRIMARY KEY,
  trainer_id     INTEGER NOT NULL REFERENCES trainer(id) ON DELETE CASCADE,
  state          TEXT    NOT NULL CHECK (state IN ('waiting', 'flying', 'ended')),
  setup_json     TEXT    NOT NULL,
  token_id       INTEGER,
  end_reason     TEXT,
  simulation_id  INTEGER REFERENCES simulation(id) ON DELETE SET NULL,
  verdict_json   TEXT,
  created_at     TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  ended_at       TEXT
);
CREATE INDEX trainer_session_by_state ON trainer_session(state);

-- Rotary schema, version 10: the answers to requests sent with an Idempotency-Key
-- (issue 15). A client that retries an import or a run's creation after a lost
-- response gets the first answer again instead of doing it twice. Keyed per caller
-- (API token) and route; kept for a day.
CREATE TABLE idempotency_key (
  token_id        INTEGER NOT NULL,           -- 0 for none
  route           TEXT    NOT NULL,           -- the route pattern, e.g. POST /api/v1/runs
  key             TEXT    NOT NULL CHECK (length(key) BETWEEN 1 AND 255),
  request_sha256  TEXT    NOT NULL,           -- of the target and body: a key is for one request
  status          INTEGER NOT NULL,
  location        TEXT,
  body            TEXT    NOT NULL,
  created_at      TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  PRIMARY KEY (token_id, route, key)
) WITHOUT ROWID;
CREATE INDEX idempotency_key_by_age ON idempotency_key(created_at);

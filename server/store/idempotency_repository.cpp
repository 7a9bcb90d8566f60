#include "server/store/idempotency_repository.hpp"

namespace rotary::store {

std::optional<IdempotentAnswer> find_idempotent_answer(Connection& c, Id token_id, const std::string& route,
                                                       const std::string& key) {
  return first_row(c.cached("SELECT request_sha256, status, location, body FROM idempotency_key "
                            "WHERE token_id = ? AND route = ? AND key = ?")
                       .bind_all(token_id, route, key),
                   [](const Statement& st) {
                     Row row(st);
                     IdempotentAnswer a;
                     a.request_sha256 = row.text();
                     a.status = static_cast<int>(row.integer());
                     a.location = row.optional_text();
                     a.body = row.text();
                     return a;
                   });
}

void insert_idempotent_answer(Connection& c, Id token_id, const std::string& route, const std::string& key,
                              const IdempotentAnswer& answer) {
  c.cached("DELETE FROM idempotency_key WHERE created_at < strftime('%Y-%m-%dT%H:%M:%fZ', 'now', '-1 day')").run();
  c.cached(
       "INSERT INTO idempotency_key(token_id, route, key, request_sha256, status, location, body) "
       "VALUES (?,?,?,?,?,?,?)")
      .bind_all(token_id, route, key, answer.request_sha256, static_cast<std::int64_t>(answer.status), answer.location,
                answer.body)
      .run();
}

}  // namespace rotary::store

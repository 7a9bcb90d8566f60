#pragma once
// Idempotency-Key on the routes that create (an import, a run): a client that
// retries after a lost response must not import every row again or queue a second
// run. The first answer is kept with the key in the very transaction that did the
// work, so the two are stored together or not at all; a retry with the same key and
// the same request (target and body) gets that answer again, marked
// `Idempotent-Replayed: true`; the same key with another request is a 422. Keys are
// per caller (API token) and path, kept for a day.
#include <optional>
#include <string>

#include "server/api/http_types.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::api {

class RouteContext;

class Idempotency {
 public:
  // Reads the header; a malformed key is a 400.
  explicit Idempotency(const RouteContext& ctx);
  [[nodiscard]] bool requested() const { return key_.has_value(); }
  // Inside the write transaction: the answer given before to this request, if any.
  [[nodiscard]] std::optional<Response> replay(store::Connection& c) const;
  // Inside the same transaction as the work: keeps `answer` for retries.
  void remember(store::Connection& c, const Response& answer) const;

 private:
  std::optional<std::string> key_;
  std::int64_t token_id_ = 0;
  std::string path_;
  std::string request_sha256_;
};

}  // namespace rotary::api

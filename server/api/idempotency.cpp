#include "server/api/idempotency.hpp"

#include <algorithm>

#include "server/api/auth.hpp"
#include "server/api/problem.hpp"
#include "server/api/router.hpp"
#include "server/store/idempotency_repository.hpp"

namespace rotary::api {

Idempotency::Idempotency(const RouteContext& ctx) {
  const auto header = ctx.http.header("idempotency-key");
  if (!header) return;
  const std::string key(*header);
  const bool printable = std::all_of(key.begin(), key.end(), [](unsigned char c) { return c >= 0x21 && c <= 0x7e; });
  if (key.empty() || key.size() > 255 || !printable) {
    throw bad_request("Idempotency-Key must be 1 to 255 printable characters without spaces (a UUID will do)");
  }
  key_ = key;
  token_id_ = ctx.principal ? ctx.principal->token_id : 0;
  path_ = std::string(method_name(ctx.http.method)) + " " + std::string(ctx.target.path);
  request_sha256_ = sha256_hex(ctx.http.target + "\n" + ctx.http.body);
}

std::optional<Response> Idempotency::replay(store::Connection& c) const {
  if (!key_) return std::nullopt;
  const auto stored = store::find_idempotent_answer(c, token_id_, path_, *key_);
  if (!stored) return std::nullopt;
  if (stored->request_sha256 != request_sha256_) {
    throw ApiError(422, "idempotency-key-reused", "Idempotency-Key reused",
                   "this Idempotency-Key was used for another request (a different target or body) in the last day; "
                   "a new request needs a new key",
                   {{"field", "Idempotency-Key"}});
  }
  Response r;
  r.status = stored->status;
  r.body = stored->body;
  if (stored->location) r.with_header("location", *stored->location);
  r.with_header("idempotent-replayed", "true");
  return r;
}

void Idempotency::remember(store::Connection& c, const Response& answer) const {
  if (!key_) return;
  store::IdempotentAnswer a;
  a.request_sha256 = request_sha256_;
  a.status = answer.status;
  a.body = answer.body;
  for (const auto& h : answer.headers) {
    if (h.name == "location") a.location = h.value;
  }
  store::insert_idempotent_answer(c, token_id_, path_, *key_, a);
}

}  // namespace rotary::api

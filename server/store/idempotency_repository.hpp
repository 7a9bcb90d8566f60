#pragma once
// The stored answers to requests made with an Idempotency-Key (schema 0010).
#include <optional>
#include <string>

#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

struct IdempotentAnswer {
  std::string request_sha256;
  int status = 0;
  std::optional<std::string> location;
  std::string body;
};

std::optional<IdempotentAnswer> find_idempotent_answer(Connection& c, Id token_id, const std::string& route,
                                                       const std::string& key);
// Keeps the answer, and drops answers older than a day.
void insert_idempotent_answer(Connection& c, Id token_id, const std::string& route, const std::string& key,
                              const IdempotentAnswer& answer);

}  // namespace rotary::store

#pragma once
// API tokens (only their SHA-256 is stored) and the audit log.
#include <optional>
#include <string>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

Id insert_token(Connection& c, const std::string& name, Role role, const std::string& sha256_hex);
std::vector<TokenRecord> list_tokens(Connection& c);  // revoked ones too
std::vector<TokenRecord> list_active_tokens(Connection& c);
std::optional<TokenRecord> find_token(Connection& c, Id id);
bool revoke_token(Connection& c, Id id);  // false if absent or already revoked
std::int64_t count_tokens(Connection& c);

Id append_audit(Connection& c, const AuditEntry& e);

struct AuditRecord {
  Id id = 0;
  std::string at;
  AuditEntry entry;
};
std::vector<AuditRecord> list_audit(Connection& c, std::size_t limit);

}  // namespace rotary::store

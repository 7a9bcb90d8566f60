#include "server/store/token_repository.hpp"

#include "analysis/text/enum_names.hpp"

namespace rotary::store {

namespace {

constexpr analysis::EnumNames<Role, 3> role_names{
    {{{Role::admin, "admin"}, {Role::operator_, "operator"}, {Role::engineer, "engineer"}}}};

}  // namespace

std::string_view role_name(Role r) { return role_names.name(r); }

std::optional<Role> role_from_name(std::string_view name) { return role_names.value(name); }

namespace {

constexpr const char* token_select = "SELECT id, name, role, sha256_hex, created_at, revoked_at FROM api_token ";

TokenRecord read_token(const Statement& st) {
  Row row(st);
  TokenRecord t;
  t.id = row.integer();
  t.name = row.text();
  t.role = role_from_name(row.text()).value_or(Role::engineer);
  t.sha256_hex = row.text();
  t.created_at = row.text();
  t.revoked_at = row.optional_text();
  return t;
}

AuditRecord read_audit(const Statement& st) {
  Row row(st);
  AuditRecord r;
  r.id = row.integer();
  r.at = row.text();
  r.entry.token_id = row.optional_integer();
  if (auto role = row.optional_text()) r.entry.role = role_from_name(*role);
  r.entry.action = row.text();
  r.entry.target = row.text();
  r.entry.detail_json = row.text();
  return r;
}

std::optional<std::string_view> role_text(const std::optional<Role>& role) {
  if (!role) return std::nullopt;
  return role_name(*role);
}

}  // namespace

Id insert_token(Connection& c, const std::string& name, Role role, const std::string& sha256_hex) {
  c.cached("INSERT INTO api_token(name, role, sha256_hex) VALUES (?,?,?)")
      .bind_all(name, role_name(role), sha256_hex)
      .run();
  return c.last_insert_rowid();
}

std::vector<TokenRecord> list_tokens(Connection& c) {
  return all_rows(c.cached(std::string(token_select) + "ORDER BY id"), read_token);
}

std::vector<TokenRecord> list_active_tokens(Connection& c) {
  return all_rows(c.cached(std::string(token_select) + "WHERE revoked_at IS NULL ORDER BY id"), read_token);
}

std::optional<TokenRecord> find_token(Connection& c, Id id) {
  return first_row(c.cached(std::string(token_select) + "WHERE id = ?").bind_all(id), read_token);
}

bool revoke_token(Connection& c, Id id) {
  c.cached(
       "UPDATE api_token SET revoked_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ? AND revoked_at IS NULL")
      .bind_all(id)
      .run();
  return c.changes() > 0;
}

std::int64_t count_tokens(Connection& c) {
  auto& st = c.cached("SELECT count(*) FROM api_token");
  return st.step() ? st.get_int64(0) : 0;
}

Id append_audit(Connection& c, const AuditEntry& e) {
  c.cached("INSERT INTO audit_log(token_id, role, action, target, detail) VALUES (?,?,?,?,?)")
      .bind_all(e.token_id, role_text(e.role), e.action, e.target, e.detail_json)
      .run();
  return c.last_insert_rowid();
}

std::vector<AuditRecord> list_audit(Connection& c, std::size_t limit) {
  return all_rows(
      c.cached("SELECT id, at, token_id, role, action, target, detail FROM audit_log ORDER BY id DESC LIMIT ?")
          .bind_all(static_cast<std::int64_t>(limit)),
      read_audit);
}

}  // namespace rotary::store

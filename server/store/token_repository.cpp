#include "server/store/token_repository.hpp"

namespace rotary::store {

std::string_view role_name(Role r) {
  switch (r) {
    case Role::admin:
      return "admin";
    case Role::operator_:
      return "operator";
    case Role::engineer:
      return "engineer";
  }
  return "engineer";
}

std::optional<Role> role_from_name(std::string_view name) {
  if (name == "admin") return Role::admin;
  if (name == "operator") return Role::operator_;
  if (name == "engineer") return Role::engineer;
  return std::nullopt;
}

namespace {

constexpr const char* token_select = "SELECT id, name, role, sha256_hex, created_at, revoked_at FROM api_token ";

TokenRecord read_token(const Statement& st) {
  TokenRecord t;
  t.id = st.get_int64(0);
  t.name = st.get_text(1);
  t.role = role_from_name(st.get_text(2)).value_or(Role::engineer);
  t.sha256_hex = st.get_text(3);
  t.created_at = st.get_text(4);
  t.revoked_at = st.get_optional_text(5);
  return t;
}

std::vector<TokenRecord> read_tokens(Statement& st) {
  std::vector<TokenRecord> out;
  while (st.step()) out.push_back(read_token(st));
  return out;
}

}  // namespace

Id insert_token(Connection& c, const std::string& name, Role role, const std::string& sha256_hex) {
  auto& st = c.cached("INSERT INTO api_token(name, role, sha256_hex) VALUES (?,?,?)");
  st.bind(1, name).bind(2, role_name(role)).bind(3, sha256_hex).run();
  return c.last_insert_rowid();
}

std::vector<TokenRecord> list_tokens(Connection& c) {
  return read_tokens(c.cached(std::string(token_select) + "ORDER BY id"));
}

std::vector<TokenRecord> list_active_tokens(Connection& c) {
  return read_tokens(c.cached(std::string(token_select) + "WHERE revoked_at IS NULL ORDER BY id"));
}

std::optional<TokenRecord> find_token(Connection& c, Id id) {
  auto& st = c.cached(std::string(token_select) + "WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_token(st);
}

bool revoke_token(Connection& c, Id id) {
  auto& st = c.cached(
      "UPDATE api_token SET revoked_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ? AND revoked_at IS NULL");
  st.bind(1, id).run();
  return c.changes() > 0;
}

std::int64_t count_tokens(Connection& c) {
  auto& st = c.cached("SELECT count(*) FROM api_token");
  return st.step() ? st.get_int64(0) : 0;
}

Id append_audit(Connection& c, const AuditEntry& e) {
  auto& st = c.cached("INSERT INTO audit_log(token_id, role, action, target, detail) VALUES (?,?,?,?,?)");
  st.bind(1, e.token_id);
  if (e.role) {
    st.bind(2, role_name(*e.role));
  } else {
    st.bind_null(2);
  }
  st.bind(3, e.action).bind(4, e.target).bind(5, e.detail_json).run();
  return c.last_insert_rowid();
}

std::vector<AuditRecord> list_audit(Connection& c, std::size_t limit) {
  auto& st = c.cached("SELECT id, at, token_id, role, action, target, detail FROM audit_log ORDER BY id DESC LIMIT ?");
  st.bind(1, static_cast<std::int64_t>(limit));
  std::vector<AuditRecord> out;
  while (st.step()) {
    AuditRecord r;
    r.id = st.get_int64(0);
    r.at = st.get_text(1);
    r.entry.token_id = st.get_optional_int64(2);
    if (auto role = st.get_optional_text(3)) r.entry.role = role_from_name(*role);
    r.entry.action = st.get_text(4);
    r.entry.target = st.get_text(5);
    r.entry.detail_json = st.get_text(6);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace rotary::store

// API tokens, the audit log, and the database's upkeep: checks and backups (admin only).
#include <spdlog/spdlog.h>

#include <charconv>
#include <fstream>

#include "acquisition/rig_auth.hpp"

#include "server/api/handler_support.hpp"
#include "server/events/event_hub.hpp"
#include "server/json/json_text.hpp"
#include "server/store/maintenance.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;

void reload_tokens(Services& s) {
  s.tokens.reload([&] { return s.store.read([](Connection& c) { return store::list_active_tokens(c); }); });
}

Response list_tokens(Services& s, const RouteContext&) {
  return s.store.read([](Connection& c) {
    boost::json::array items;
    for (const auto& t : store::list_tokens(c)) items.push_back(to_json(t));
    return json_response(200, boost::json::object{{"tokens", std::move(items)}});
  });
}

Response create_token(Services& s, const RouteContext& ctx) {
  const auto body = parse_json_body(ctx.http);
  json::FieldReader r(body, "");
  const std::string role_text = r.string("role");
  const auto role = store::role_from_name(role_text);
  if (!role) throw json::FieldError("role", "must be admin, operator or engineer");
  const std::string name = r.optional_string("name").value_or(role_text);
  if (name.size() > 200) throw json::FieldError("name", "is longer than 200 characters");
  r.finish();
  const std::string token = generate_token();
  const Id id = s.store.write([&](Connection& c) {
    const Id token_id = store::insert_token(c, name, *role, sha256_hex(token));
    store::append_audit(c, audit_entry(ctx, "token.create", "tokens/" + std::to_string(token_id),
                                       {{"role", role_text}, {"name", name}}));
    return token_id;
  });
  reload_tokens(s);
  return created({{"id", id}, {"role", role_text}, {"name", name}, {"token", token}},
                 "/api/v1/tokens/" + std::to_string(id));
}

Response delete_token(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  s.store.write([&](Connection& c) {
    const auto t = store::find_token(c, id);
    if (!t || t->revoked_at) throw not_found("token " + std::to_string(id) + " does not exist or is revoked");
    if (t->role == store::Role::admin) {
      int admins = 0;
      for (const auto& other : store::list_active_tokens(c)) admins += other.role == store::Role::admin ? 1 : 0;
      if (admins <= 1) throw conflict("token " + std::to_string(id) + " is the last admin token; create another first");
    }
    store::revoke_token(c, id);
    store::append_audit(c, audit_entry(ctx, "token.revoke", "tokens/" + std::to_string(id)));
  });
  reload_tokens(s);
  // Streams opened with the token end now, not at the next request it makes.
  if (s.events != nullptr) {
    if (const auto n = s.events->close_owned_by(id)) s.log->info("token {} revoked: {} event streams closed", id, n);
  }
  return no_content();
}

Response list_audit(Services& s, const RouteContext& ctx) {
  std::size_t limit = 100;
  if (const auto v = ctx.query("limit")) {
    const auto res = std::from_chars(v->data(), v->data() + v->size(), limit);
    if (res.ec != std::errc{} || res.ptr != v->data() + v->size() || limit == 0 || limit > 10000) {
      throw json::FieldError("limit", "must be an integer from 1 to 10000");
    }
  }
  return s.store.read([&](Connection& c) {
    boost::json::array items;
    for (const auto& a : store::list_audit(c, limit)) {
      boost::json::object o{{"id", a.id}, {"at", a.at}, {"action", a.entry.action}, {"target", a.entry.target}};
      o["token_id"] = json::or_null(a.entry.token_id);
      o["role"] = a.entry.role ? boost::json::value(store::role_name(*a.entry.role)) : boost::json::value(nullptr);
      o["detail"] = json::parse_json_text(a.entry.detail_json);
      items.push_back(std::move(o));
    }
    return json_response(200, boost::json::object{{"entries", std::move(items)}});
  });
}

Response check_database(Services& s, const RouteContext& ctx) {
  const auto kind = ctx.query("kind").value_or("full");
  if (kind != "full" && kind != "quick") throw bad_request("kind must be full or quick");
  const auto r = s.store.check(kind == "quick" ? store::CheckKind::quick : store::CheckKind::full);
  if (!r.ok) s.log->critical("database check found damage: {}", r.problems.empty() ? "" : r.problems.front());
  s.store.write([&](Connection& c) {
    return store::append_audit(c, audit_entry(ctx, "database.check", "database", {{"ok", r.ok}}));
  });
  return json_response(200, check_json(r));
}

// A backup file streamed to the client and removed once it has gone (or the
// client has).
class BackupStream {
 public:
  explicit BackupStream(std::filesystem::path path) : path_(std::move(path)), in_(path_, std::ios::binary) {
    if (!in_) throw std::runtime_error("cannot read the backup " + path_.string());
  }
  BackupStream(const BackupStream&) = delete;
  BackupStream& operator=(const BackupStream&) = delete;
  ~BackupStream() {
    in_.close();
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  bool next(std::string& out) {
    char buf[1 << 16];
    in_.read(buf, sizeof buf);
    out.append(buf, static_cast<std::size_t>(in_.gcount()));
    return static_cast<bool>(in_);
  }

 private:
  std::filesystem::path path_;
  std::ifstream in_;
};

// A consistent copy of the database, made with SQLite's online backup while runs
// go on, checked, and sent as the body (rotaryctl backup FILE keeps it).
Response backup_database(Services& s, const RouteContext& ctx) {
  const auto dir = std::filesystem::absolute(s.store.path()).parent_path() / "backups";
  std::filesystem::create_directories(dir);
  const auto file = dir / ("rotary-" + acquisition::to_hex(acquisition::random_nonce()).substr(0, 16) + ".db");
  store::BackupResult b;
  try {
    b = s.store.backup(file);
    const auto check = store::check_database_file(file, store::CheckKind::quick);
    if (!check.ok) throw std::runtime_error("the copy failed its check: " + check.problems.front());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(file, ec);
    throw;
  }
  s.log->info("backup of {} bytes made in {:.2f} s", b.bytes, b.seconds);
  s.store.write([&](Connection& c) {
    return store::append_audit(c, audit_entry(ctx, "database.backup", "database", {{"bytes", b.bytes}}));
  });
  auto stream = std::make_shared<BackupStream>(file);
  Response r;
  r.content_type = "application/vnd.sqlite3";
  r.stream = [stream](std::string& out) { return stream->next(out); };
  r.with_header("content-disposition", "attachment; filename=\"rotary-backup.db\"");
  r.with_header("x-backup-bytes", std::to_string(b.bytes));
  return r;
}

}  // namespace

void add_admin_routes(std::vector<Route>& routes) {
  const auto admin = Permission::only({role_admin});
  routes.push_back({Method::get, "/api/v1/tokens", admin, 0, "List API tokens", list_tokens});
  routes.push_back({Method::post, "/api/v1/tokens", admin, default_body_limit, "Create an API token", create_token});
  routes.push_back({Method::delete_, "/api/v1/tokens/{id}", admin, 0, "Revoke an API token", delete_token});
  routes.push_back({Method::get, "/api/v1/audit", admin, 0, "Recent audit-log entries (?limit=N)", list_audit});
  routes.push_back({Method::post, "/api/v1/admin/check", admin, 0,
                    "Check the database for damage (PRAGMA integrity_check; ?kind=quick for quick_check)",
                    check_database});
  routes.push_back({Method::post, "/api/v1/admin/backup", admin, 0,
                    "A consistent copy of the database (SQLite's online backup), as the body", backup_database});
}

}  // namespace rotary::api

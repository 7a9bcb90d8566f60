// API tokens and the audit log (admin only).
#include <charconv>

#include "server/api/handler_support.hpp"
#include "server/json/json_text.hpp"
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

}  // namespace

void add_admin_routes(std::vector<Route>& routes) {
  const auto admin = Permission::only({role_admin});
  routes.push_back({Method::get, "/api/v1/tokens", admin, 0, "List API tokens", list_tokens});
  routes.push_back({Method::post, "/api/v1/tokens", admin, default_body_limit, "Create an API token", create_token});
  routes.push_back({Method::delete_, "/api/v1/tokens/{id}", admin, 0, "Revoke an API token", delete_token});
  routes.push_back({Method::get, "/api/v1/audit", admin, 0, "Recent audit-log entries (?limit=N)", list_audit});
}

}  // namespace rotary::api

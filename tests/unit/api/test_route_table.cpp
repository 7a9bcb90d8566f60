// The route table against the written contract: who may call what, and the
// OpenAPI document, in both directions.
#include <boost/json/parse.hpp>

#include <set>

#include "server/api/assets.hpp"
#include "tests/unit/api/api_fixture.hpp"

using namespace rotary;
using api::Method;
using store::Role;

namespace {

class RouteTable : public test::ApiFixture {};

// The access policy as the foundation issue states it. Admin may call everything.
const std::map<std::string, std::set<Role>>& expected_policy() {
  static const std::set<Role> all{Role::admin, Role::operator_, Role::engineer};
  static const std::set<Role> operators{Role::admin, Role::operator_};
  static const std::set<Role> engineers{Role::admin, Role::engineer};
  static const std::set<Role> admins{Role::admin};
  static const std::set<Role> operators_and_engineers{Role::admin, Role::operator_, Role::engineer};
  static const std::map<std::string, std::set<Role>> policy = {
      {"GET /api/v1/health", all},
      {"GET /metrics", all},
      {"GET /api/v1/openapi.json", all},
      {"POST /api/v1/aircraft", operators},
      {"GET /api/v1/aircraft", all},
      {"GET /api/v1/aircraft/{id}", all},
      {"POST /api/v1/aircraft/{id}/mass-cases", engineers},
      {"GET /api/v1/mass-cases/{id}", all},
      {"PUT /api/v1/mass-cases/{id}", engineers},
      {"DELETE /api/v1/mass-cases/{id}", engineers},
      {"POST /api/v1/aircraft/{id}/configurations", operators},
      {"GET /api/v1/configurations/{id}", all},
      {"POST /api/v1/aircraft/{id}/import", operators},
      {"GET /api/v1/datasets", all},
      {"GET /api/v1/datasets/{id}", all},
      {"GET /api/v1/datasets/{id}/points", all},
      {"GET /api/v1/tokens", admins},
      {"POST /api/v1/admin/check", admins},
      {"POST /api/v1/admin/backup", admins},
      {"POST /api/v1/tokens", admins},
      {"DELETE /api/v1/tokens/{id}", admins},
      {"GET /api/v1/audit", admins},
      {"POST /api/v1/runs", operators},
      {"GET /api/v1/runs", all},
      {"GET /api/v1/runs/{id}", all},
      {"GET /api/v1/runs/{id}/points", all},
      {"POST /api/v1/runs/{id}/abort", operators},
      {"POST /api/v1/runs/{id}/resume", operators},
      {"POST /api/v1/runs/{id}/reduce", operators},
      {"GET /api/v1/rigs", all},
      {"POST /api/v1/rigs", admins},
      {"POST /api/v1/rigs/{id}/secret", admins},
      {"PUT /api/v1/rigs/{id}/calibration", operators},
      {"GET /api/v1/events", all},
      {"GET /api/v1/datasets/{id}/prediction", all},
      {"POST /api/v1/datasets/{id}/predict", all},
      {"POST /api/v1/datasets/{id}/sensitivity", all},
      {"GET /api/v1/configurations/{id}/recovery", all},
      {"GET /api/v1/aircraft/{id}/buildup", all},
      {"POST /api/v1/simulations", engineers},
      {"GET /api/v1/simulations", all},
      {"GET /api/v1/simulations/{id}", all},
      {"GET /api/v1/simulations/{id}/history", all},
      {"POST /api/v1/simulations/{id}/cancel", engineers},
      {"POST /api/v1/simulations/{id}/card", all},
      {"POST /api/v1/trainers", operators},
      {"GET /api/v1/trainers", all},
      {"GET /api/v1/trainers/{id}", all},
      {"POST /api/v1/trainers/{id}/acceptance", all},
      {"POST /api/v1/aircraft/{id}/trainer", engineers},
      {"GET /api/v1/trainer-jobs/{id}", all},
      {"POST /api/v1/trainers/{id}/cards", operators},
      {"GET /api/v1/trainers/{id}/cards", all},
      {"POST /api/v1/trainer-sessions", all},
      {"GET /api/v1/trainer-sessions", all},
      {"GET /api/v1/trainer-sessions/{id}", all},
      {"GET /api/v1/trainer-sessions/{id}/stream", all},
      {"POST /api/v1/trainer-sessions/{id}/watch", operators},
      {"GET /api/v1/trainer-sessions/{id}/watch", all},
      {"POST /api/v1/trainer-sessions/{id}/freeze", operators},
      {"POST /api/v1/trainer-sessions/{id}/reset", operators},
      {"POST /api/v1/trainer-sessions/{id}/end", all},
      {"POST /api/v1/aircraft/{id}/oscillation-tables", operators_and_engineers},
      {"GET /api/v1/aircraft/{id}/oscillation-tables", all},
      {"GET /api/v1/oscillation-tables/{id}", all},
      {"GET /api/v1/session", all},
      {"GET /", all},
      {"GET /assets/{file}", all},
      {"GET /{file}", all},
  };
  return policy;
}

std::string key(const api::Route& r) { return std::string(api::method_name(r.method)) + " " + r.pattern; }

std::string concrete(std::string pattern) {
  for (std::size_t p; (p = pattern.find("{id}")) != std::string::npos;) pattern.replace(p, 4, "1");
  for (std::size_t p; (p = pattern.find("{file}")) != std::string::npos;) pattern.replace(p, 6, "index.js");
  return pattern;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

TEST_F(RouteTable, EveryRouteHasAStatedPolicy) {
  std::set<std::string> seen;
  for (const auto& r : router_.routes()) {
    EXPECT_TRUE(expected_policy().contains(key(r))) << "route without a policy in this test: " << key(r);
    EXPECT_TRUE(seen.insert(key(r)).second) << "duplicate route " << key(r);
  }
  EXPECT_EQ(seen.size(), expected_policy().size());
}

// Every route, every role and no token: the role check comes before anything that
// could depend on the (here empty) body or the (here absent) resources.
TEST_F(RouteTable, RolesAreEnforcedOnEveryRoute) {
  for (const auto& r : router_.routes()) {
    const auto& allowed = expected_policy().at(key(r));
    const bool is_public = r.permission.kind == api::Permission::Kind::public_;
    // Public: health, and the dashboard's files (the page loads before sign-in); the
    // trainer sessions' WebSockets are opened with a ticket, not a token.
    const bool web_file = !r.pattern.starts_with("/api/") && r.pattern != "/metrics";
    const bool ticketed = r.pattern.ends_with("/stream") || (r.pattern.ends_with("/watch") && r.method == Method::get);
    EXPECT_EQ(is_public, r.pattern == "/api/v1/health" || web_file || ticketed) << key(r);
    for (auto role : {Role::admin, Role::operator_, Role::engineer}) {
      const auto resp = call({r.method, concrete(r.pattern), role, "", "", true});
      if (allowed.contains(role)) {
        EXPECT_NE(resp.status, 401) << key(r) << " as " << store::role_name(role);
        EXPECT_NE(resp.status, 403) << key(r) << " as " << store::role_name(role) << ": " << resp.body;
      } else {
        EXPECT_EQ(resp.status, 403) << key(r) << " as " << store::role_name(role);
        expect_problem(resp, 403);
      }
    }
    const auto anonymous = call({r.method, concrete(r.pattern), std::nullopt, "", "", true});
    if (web_file) {
      expect_problem(anonymous, 404);  // no --web-dir in these tests
    } else if (ticketed) {
      expect_problem(anonymous, 426);  // not a WebSocket upgrade: told to upgrade
    } else if (is_public) {
      EXPECT_EQ(anonymous.status, 200) << key(r);
    } else {
      expect_problem(anonymous, 401);
    }
  }
}

TEST_F(RouteTable, TheOpenApiDocumentDescribesExactlyTheRoutes) {
  const auto doc = boost::json::parse(api::openapi_document());
  EXPECT_EQ(doc.at("openapi").as_string(), "3.1.0");
  std::set<std::string> documented;
  std::map<std::string, std::set<std::string>> documented_roles;
  for (const auto& [path, item] : doc.at("paths").as_object()) {
    for (const auto& [method, op] : item.as_object()) {
      std::string m = lower(method);
      for (auto& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const std::string k = m + " " + std::string(path);
      documented.insert(k);
      for (const auto& role : op.at("x-roles").as_array()) documented_roles[k].insert(std::string(role.as_string()));
    }
  }
  std::set<std::string> routed;
  for (const auto& r : router_.routes()) {
    routed.insert(key(r));
    EXPECT_TRUE(documented.contains(key(r))) << "not in openapi.json: " << key(r);
  }
  for (const auto& k : documented) EXPECT_TRUE(routed.contains(k)) << "documented but not routed: " << k;
  // The roles the document promises are the roles the router enforces.
  for (const auto& r : router_.routes()) {
    if (!documented_roles.contains(key(r))) continue;
    std::set<std::string> enforced;
    if (r.permission.kind == api::Permission::Kind::public_) {
      enforced = {"public"};
    } else {
      for (auto role : {Role::admin, Role::operator_, Role::engineer}) {
        if (r.permission.allows(role)) enforced.insert(std::string(store::role_name(role)));
      }
    }
    EXPECT_EQ(documented_roles.at(key(r)), enforced) << key(r);
  }
}

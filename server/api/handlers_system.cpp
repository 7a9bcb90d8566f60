// Health, metrics and the OpenAPI document.
#include "server/api/assets.hpp"
#include "server/api/handler_support.hpp"
#include "server/api/metrics.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"

namespace rotary::api {
namespace {

Response health(Services& s, const RouteContext&) {
  // A read proves the database answers, not only that the process is alive.
  bool db_ok = true;
  try {
    s.store.read([](store::Connection& c) { c.cached("SELECT 1").step(); });
  } catch (const std::exception&) {
    db_ok = false;
  }
  return json_response(db_ok ? 200 : 503, boost::json::object{{"status", db_ok ? "ok" : "unavailable"},
                                                              {"version", s.version},
                                                              {"schema_version", s.store.schema_version()}});
}

Response metrics(Services& s, const RouteContext&) {
  const auto points = s.store.read([](store::Connection& c) { return store::count_points(c); });
  Response r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  r.body = s.metrics.render(
      {{"rotary_points_stored", "Test points in the database.", static_cast<double>(points)},
       {"rotary_active_tokens", "API tokens that are not revoked.", static_cast<double>(s.tokens.size())}});
  return r;
}

Response openapi(Services&, const RouteContext&) {
  Response r;
  r.content_type = "application/json";
  r.body = std::string(openapi_document());
  return r;
}

}  // namespace

void add_system_routes(std::vector<Route>& routes) {
  routes.push_back({Method::get, "/api/v1/health", Permission::public_access(), 0, "Liveness and versions", health});
  routes.push_back({Method::get, "/metrics", Permission::any_role(), 0, "Prometheus metrics", metrics});
  routes.push_back(
      {Method::get, "/api/v1/openapi.json", Permission::any_role(), 0, "This API as OpenAPI 3.1", openapi});
}

}  // namespace rotary::api

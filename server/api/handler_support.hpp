#pragma once
// Small helpers shared by the handler files.
#include <boost/json/object.hpp>

#include <string>
#include <vector>

#include "analysis/text/number_text.hpp"
#include "server/api/json_codec.hpp"
#include "server/api/problem.hpp"
#include "server/api/router.hpp"
#include "server/json/field_reader.hpp"
#include "server/json/json_text.hpp"
#include "server/store/records.hpp"
#include "server/store/require.hpp"

namespace rotary::store {
struct CheckResult;
}

namespace rotary::api {

// A database check as the API shows it (health, POST /api/v1/admin/check).
boost::json::object check_json(const store::CheckResult& r);

inline constexpr store::Role role_admin = store::Role::admin;
inline constexpr store::Role role_operator = store::Role::operator_;
inline constexpr store::Role role_engineer = store::Role::engineer;

// An audit entry for the caller of `ctx`.
inline store::AuditEntry audit_entry(const RouteContext& ctx, std::string action, std::string target,
                                     const boost::json::object& detail = {}) {
  store::AuditEntry e;
  if (ctx.principal) {
    e.token_id = ctx.principal->token_id;
    e.role = ctx.principal->role;
  }
  e.action = std::move(action);
  e.target = std::move(target);
  e.detail_json = json::to_json_text(detail);
  return e;
}

// The number at `key`, `fallback` when absent; a 422 naming the field outside [lo, hi].
template <class T>
T ranged(json::FieldReader& r, std::string_view key, T fallback, double lo, double hi) {
  if (!r.has(key)) return fallback;
  const double v = std::is_integral_v<T> ? static_cast<double>(r.integer(key)) : r.number(key);
  if (v < lo || v > hi) {
    throw json::FieldError(r.path_of(key), "must be within [" + analysis::format_shortest(lo) + ", " +
                                               analysis::format_shortest(hi) + "]");
  }
  return static_cast<T>(v);
}

// 1 to 64 letters, digits, '-', '_' or '.' (so "x@in-process", the in-process rig's
// hello, is never a rig a TCP connection could register as).
bool valid_rig_id(const std::string& id);

inline Response created(const boost::json::object& body, const std::string& location) {
  Response r = json_response(201, body);
  r.with_header("location", location);
  return r;
}

inline Response no_content() {
  Response r;
  r.status = 204;
  r.content_type.clear();
  return r;
}

void add_system_routes(std::vector<Route>& routes);
void add_aircraft_routes(std::vector<Route>& routes);
void add_import_routes(std::vector<Route>& routes);
void add_dataset_routes(std::vector<Route>& routes);
void add_admin_routes(std::vector<Route>& routes);
void add_run_routes(std::vector<Route>& routes);
void add_rig_routes(std::vector<Route>& routes);
void add_event_routes(std::vector<Route>& routes);
void add_prediction_routes(std::vector<Route>& routes);
void add_export_routes(std::vector<Route>& routes);
void add_simulation_routes(std::vector<Route>& routes);
void add_oscillation_routes(std::vector<Route>& routes);
void add_trainer_routes(std::vector<Route>& routes);
void add_trainer_session_routes(std::vector<Route>& routes);
void add_web_routes(std::vector<Route>& routes);  // last: "/{file}" matches any one segment

}  // namespace rotary::api

#pragma once
// The route table and the pure request → response function: path matching (404,
// 405 with Allow), authentication and roles (401, 403), body rules (411, 413), and
// the mapping of every exception to problem+json.
#include <atomic>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/api/auth.hpp"
#include "server/api/http_types.hpp"
#include "server/api/services.hpp"
#include "server/api/url.hpp"

namespace rotary::store {
class SqliteError;
}

namespace rotary::api {

inline constexpr std::size_t default_body_limit = std::size_t{1} << 20;  // 1 MiB
inline constexpr std::size_t import_body_limit = std::size_t{32} << 20;  // 32 MiB

// Who may call a route. Admin may call every route.
struct Permission {
  enum class Kind { public_, any_role, roles };
  Kind kind = Kind::any_role;
  std::vector<store::Role> roles;

  static Permission public_access() { return {Kind::public_, {}}; }
  static Permission any_role() { return {Kind::any_role, {}}; }
  static Permission only(std::vector<store::Role> r) { return {Kind::roles, std::move(r)}; }
  [[nodiscard]] bool allows(store::Role r) const;
};

class RouteContext {
 public:
  RouteContext(const Request& request, const Target& parsed_target,
               std::vector<std::pair<std::string_view, std::string>> params, std::optional<Principal> caller)
      : http(request), target(parsed_target), principal(std::move(caller)), params_(std::move(params)) {}

  // A path parameter that must be a positive integer id (404 otherwise: no such thing).
  [[nodiscard]] store::Id id(std::string_view name) const;
  // A path parameter as it was given (decoded).
  [[nodiscard]] const std::string& param(std::string_view name) const;
  [[nodiscard]] std::optional<std::string_view> query(std::string_view name) const { return target.param(name); }

  const Request& http;
  const Target& target;
  std::optional<Principal> principal;

 private:
  std::vector<std::pair<std::string_view, std::string>> params_;
};

using Handler = std::function<Response(Services&, const RouteContext&)>;

struct Route {
  Method method = Method::get;
  std::string pattern;  // "/api/v1/aircraft/{id}/import"
  Permission permission;
  std::size_t body_limit = 0;  // 0: the route takes no body
  std::string summary;
  Handler handler;
};

struct Preflight {
  std::optional<Response> reject;  // answer now, without reading the body
  std::size_t body_limit = default_body_limit;
  std::string route;
};

class Router {
 public:
  Router(Services& services, std::vector<Route> routes);
  Router(const Router&) = delete;  // pattern_segments_ points into routes_
  Router& operator=(const Router&) = delete;

  // Decides what it can from the request line and headers alone (`req.body` unused).
  [[nodiscard]] Preflight preflight(const Request& req) const;
  [[nodiscard]] Response handle(const Request& req) const;
  [[nodiscard]] const std::vector<Route>& routes() const { return routes_; }

 private:
  struct Match {
    const Route* route = nullptr;
    std::vector<std::pair<std::string_view, std::string>> params;
  };
  // A rejection, or the matched route with its parameters and caller.
  struct Resolved {
    std::optional<Response> reject;
    Match match;
    std::optional<Principal> principal;
  };
  Resolved resolve(const Request& req, const Target& target) const;
  Response invoke(const Route& route, const RouteContext& ctx) const;
  std::optional<Response> storage_problem(const store::SqliteError& e, const RouteContext& ctx) const;
  Response out_of_descriptors(const std::string& what) const;

  Services& services_;
  mutable std::atomic<std::int64_t> last_descriptor_warning_{std::numeric_limits<std::int64_t>::min() / 2};
  std::vector<Route> routes_;
  std::vector<std::vector<std::string_view>> pattern_segments_;  // per route, into routes_
};

// Every route of rotaryd.
std::vector<Route> api_routes();

}  // namespace rotary::api

#include "server/api/router.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <system_error>

#include "server/api/problem.hpp"
#include "server/json/input_error.hpp"
#include "server/store/require.hpp"
#include "server/store/sqlite.hpp"
#include "server/store/store.hpp"

namespace rotary::api {
namespace {

bool segment_is_param(std::string_view s) { return s.size() > 2 && s.front() == '{' && s.back() == '}'; }

bool match_pattern(const std::vector<std::string_view>& pat, const std::vector<std::string_view>& path,
                   std::vector<std::pair<std::string_view, std::string>>& params) {
  if (pat.size() != path.size()) return false;
  params.clear();
  for (std::size_t i = 0; i < pat.size(); ++i) {
    if (segment_is_param(pat[i])) {
      params.emplace_back(pat[i].substr(1, pat[i].size() - 2), std::string(path[i]));
    } else if (pat[i] != path[i]) {
      return false;
    }
  }
  return true;
}

bool has_body_framing(const Request& req) {
  return req.header("content-length").has_value() || req.header("transfer-encoding").has_value();
}

std::optional<std::size_t> content_length(const Request& req) {
  const auto v = req.header("content-length");
  if (!v) return std::nullopt;
  std::size_t n = 0;
  const auto res = std::from_chars(v->data(), v->data() + v->size(), n);
  if (res.ec != std::errc{} || res.ptr != v->data() + v->size()) return std::nullopt;
  return n;
}

}  // namespace

bool Permission::allows(store::Role r) const {
  switch (kind) {
    case Kind::public_:
    case Kind::any_role:
      return true;
    case Kind::roles:
      return r == store::Role::admin || std::find(roles.begin(), roles.end(), r) != roles.end();
  }
  return false;
}

const std::string& RouteContext::param(std::string_view name) const {
  for (const auto& [k, v] : params_) {
    if (k == name) return v;
  }
  throw std::logic_error("route has no parameter " + std::string(name));
}

store::Id RouteContext::id(std::string_view name) const {
  for (const auto& [k, v] : params_) {
    if (k != name) continue;
    store::Id id = 0;
    const auto res = std::from_chars(v.data(), v.data() + v.size(), id);
    if (res.ec != std::errc{} || res.ptr != v.data() + v.size() || id <= 0) {
      throw not_found("'" + v + "' is not an id (ids are positive integers)");
    }
    return id;
  }
  throw std::logic_error("route has no parameter " + std::string(name));
}

Router::Router(Services& services, std::vector<Route> routes) : services_(services), routes_(std::move(routes)) {
  // Split once: matching runs on every request. The views point into routes_.
  for (const auto& r : routes_) pattern_segments_.push_back(path_segments(r.pattern));
}

Router::Resolved Router::resolve(const Request& req, const Target& target) const {
  Resolved out;
  const auto segments = path_segments(target.path);
  std::vector<std::string_view> allowed;
  std::vector<std::pair<std::string_view, std::string>> params;
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    const Route& route = routes_[i];
    if (!match_pattern(pattern_segments_[i], segments, params)) continue;
    // HEAD is answered as GET; the server sends the headers only.
    const Method wanted = req.method == Method::head ? Method::get : req.method;
    if (route.method == wanted) {
      out.match = {&route, params};
      break;
    }
    allowed.push_back(method_name(route.method));
  }
  if (out.match.route == nullptr) {
    if (allowed.empty()) {
      out.reject = problem_response(404, "not-found", "Not found", "no resource at " + target.path);
    } else {
      std::string allow;
      for (auto m : allowed) allow += (allow.empty() ? "" : ", ") + std::string(m);
      out.reject = problem_response(
          405, "method-not-allowed", "Method not allowed",
          std::string(method_name(req.method)) + " is not allowed on " + target.path + "; allowed: " + allow);
      out.reject->with_header("allow", allow);
    }
    return out;
  }
  const Route& route = *out.match.route;
  out.reject.reset();
  if (route.permission.kind != Permission::Kind::public_) {
    const auto token = bearer_token(req.header("authorization"));
    if (!token) {
      out.reject = problem_response(unauthorized("this route needs 'Authorization: Bearer <token>'"));
      return out;
    }
    out.principal = services_.tokens.authenticate(*token);
    if (!out.principal) {
      out.reject = problem_response(unauthorized("the token is not valid (unknown or revoked)"));
      return out;
    }
    if (!route.permission.allows(out.principal->role)) {
      std::string need;
      for (auto r : route.permission.roles) need += (need.empty() ? "" : " or ") + std::string(store::role_name(r));
      out.reject = problem_response(forbidden("the " + std::string(store::role_name(out.principal->role)) +
                                              " role may not " + std::string(method_name(req.method)) + " " +
                                              route.pattern + "; it needs " + need));
      return out;
    }
  }
  if (route.body_limit > 0 && !has_body_framing(req)) {
    out.reject = problem_response(411, "length-required", "Length required",
                                  "this route takes a body: send Content-Length (or chunked transfer encoding)");
  } else if (const auto n = content_length(req); n && route.body_limit > 0 && *n > route.body_limit) {
    out.reject = problem_response(
        413, "payload-too-large", "Payload too large",
        "the body is " + std::to_string(*n) + " bytes; the limit on this route is " + std::to_string(route.body_limit));
  } else if (const auto m = content_length(req); m && route.body_limit == 0 && *m > 0) {
    out.reject = problem_response(413, "payload-too-large", "Payload too large", "this route takes no body");
  }
  return out;
}

Preflight Router::preflight(const Request& req) const {
  Preflight p;
  const auto target = parse_target(req.target);
  if (!target) {
    p.reject = problem_response(400, "bad-request", "Bad request", "the request target is not a valid path");
    return p;
  }
  Resolved r = resolve(req, *target);
  if (r.match.route != nullptr) {
    p.route = r.match.route->pattern;
    p.body_limit = r.match.route->body_limit;
  }
  if (r.reject) {
    r.reject->route = p.route;
    p.reject = std::move(r.reject);
  }
  return p;
}

Response Router::handle(const Request& req) const {
  const auto target = parse_target(req.target);
  if (!target) return problem_response(400, "bad-request", "Bad request", "the request target is not a valid path");
  Resolved r = resolve(req, *target);
  if (r.reject) {
    if (r.match.route != nullptr) r.reject->route = r.match.route->pattern;
    return std::move(*r.reject);
  }
  const RouteContext ctx(req, *target, std::move(r.match.params), std::move(r.principal));
  Response resp = invoke(*r.match.route, ctx);
  resp.route = r.match.route->pattern;
  return resp;
}

// The process has no file descriptor left: a 503 to retry, and one log line a minute
// however many requests meet it.
Response Router::out_of_descriptors(const std::string& what) const {
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  auto last = last_descriptor_warning_.load();
  if (now - last > std::chrono::steady_clock::duration(std::chrono::minutes(1)).count() &&
      last_descriptor_warning_.compare_exchange_strong(last, now)) {
    services_.log->warn(
        "out of file descriptors ({}): requests answered 503 until some are free; raise the limit "
        "(ulimit -n) or lower the load",
        what);
  }
  Response r = problem_response(503, "out-of-descriptors", "Service unavailable",
                                "rotaryd has no file descriptor left to serve this request; retry shortly");
  r.with_header("retry-after", "2");
  return r;
}

// SQLite's codes for the storage itself, said as what happened.
std::optional<Response> Router::storage_problem(const store::SqliteError& e, const RouteContext& ctx) const {
  if (e.is_disk_full()) {
    services_.log->error("request {}: the database's disk is full: {}", ctx.http.request_id, e.what());
    return problem_response(507, "disk-full", "Insufficient storage",
                            "the database's disk is full: nothing of this request was stored (free space on the disk "
                            "of the data directory; GET /api/v1/health shows disk_free_bytes)");
  }
  if (e.is_cannot_open()) return out_of_descriptors(e.what());
  if (e.is_corrupt()) {
    services_.log->critical("request {}: the database is damaged: {}", ctx.http.request_id, e.what());
    return problem_response(500, "database-corrupt", "Database damaged",
                            "the database file is damaged (request " + ctx.http.request_id +
                                "); an admin checks it with POST /api/v1/admin/check and restores the last backup");
  }
  return std::nullopt;
}

Response Router::invoke(const Route& route, const RouteContext& ctx) const {
  try {
    return route.handler(services_, ctx);
  } catch (const ApiError& e) {
    return problem_response(e);
  } catch (const json::FieldError& e) {
    return problem_response(ApiError(422, "invalid-field", "Invalid value", e.what(), {{"field", e.field()}}));
  } catch (const json::SyntaxError& e) {
    return problem_response(bad_request(e.what(), {{"line", e.line()}, {"column", e.column()}}));
  } catch (const store::NotFound& e) {
    return problem_response(not_found(e.what()));
  } catch (const store::StoreStopped& e) {
    return problem_response(503, "unavailable", "Service unavailable", e.what());
  } catch (const store::SqliteError& e) {
    if (e.is_busy()) {
      Response r = problem_response(503, "busy", "Service busy", "the database is busy; retry shortly");
      r.with_header("retry-after", "1");
      return r;
    }
    if (e.is_constraint()) {
      return problem_response(409, "conflict", "Conflict", "the change conflicts with stored data");
    }
    if (auto r = storage_problem(e, ctx)) return std::move(*r);
    services_.log->error("request {} {} {}: database error: {}", ctx.http.request_id, method_name(ctx.http.method),
                         ctx.target.path, e.what());
    return problem_response(500, "internal", "Internal error",
                            "a database error occurred (request " + ctx.http.request_id + ")");
  } catch (const std::system_error& e) {
    if (e.code() == std::errc::too_many_files_open || e.code() == std::errc::too_many_files_open_in_system) {
      return out_of_descriptors(e.what());
    }
    services_.log->error("request {} {} {}: {}", ctx.http.request_id, method_name(ctx.http.method), ctx.target.path,
                         e.what());
    return problem_response(500, "internal", "Internal error",
                            "an internal error occurred (request " + ctx.http.request_id + ")");
  } catch (const std::exception& e) {
    services_.log->error("request {} {} {}: {}", ctx.http.request_id, method_name(ctx.http.method), ctx.target.path,
                         e.what());
    return problem_response(500, "internal", "Internal error",
                            "an internal error occurred (request " + ctx.http.request_id + ")");
  }
}

}  // namespace rotary::api

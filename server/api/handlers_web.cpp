// The dashboard's files (web/dist, see web/README.md) and the caller's own session.
// The files are public: the page must load before anyone has signed in; everything
// it shows comes from the token-checked API.
#include "server/api/auth.hpp"
#include "server/api/handler_support.hpp"
#include "server/api/web_root.hpp"

namespace rotary::api {
namespace {

bool accepts_gzip(const Request& req) {
  const auto v = req.header("accept-encoding");
  return v && v->find("gzip") != std::string_view::npos;
}

Response serve(Services& s, const RouteContext& ctx, std::string_view folder, std::string_view name) {
  if (s.web == nullptr || !s.web->built()) {
    throw not_found("the dashboard is not built: run 'cd web && npm ci && npm run build' (rotaryd serves " +
                    (s.web ? s.web->dir().string() : std::string("no --web-dir")) + ")");
  }
  auto file = s.web->find(folder, name, accepts_gzip(ctx.http));
  if (!file) throw not_found("no file " + std::string(ctx.target.path) + " in the dashboard");
  Response r;
  r.with_header("cache-control", file->cache_control);
  r.with_header("etag", file->etag);
  r.with_header("vary", "accept-encoding");
  r.with_header("x-content-type-options", "nosniff");
  if (const auto inm = ctx.http.header("if-none-match"); inm && *inm == file->etag) {
    r.status = 304;
    r.content_type.clear();
    return r;
  }
  if (file->content_type.starts_with("text/html")) {
    // Scripts and connections from rotaryd only: the page needs nothing else (uPlot
    // sets inline styles, hence 'unsafe-inline' for styles alone).
    r.with_header("content-security-policy",
                  "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: "
                  "blob:; connect-src 'self'; frame-ancestors 'none'");
  }
  if (file->gzip) r.with_header("content-encoding", "gzip");
  r.content_type = std::move(file->content_type);
  r.body = std::move(file->body);
  return r;
}

Response index(Services& s, const RouteContext& ctx) { return serve(s, ctx, "", "index.html"); }
Response top_file(Services& s, const RouteContext& ctx) { return serve(s, ctx, "", ctx.param("file")); }
Response asset(Services& s, const RouteContext& ctx) { return serve(s, ctx, "assets", ctx.param("file")); }

Response session(Services&, const RouteContext& ctx) {
  return json_response(200, boost::json::object{{"role", store::role_name(ctx.principal->role)},
                                                {"token_id", ctx.principal->token_id},
                                                {"name", ctx.principal->name}});
}

}  // namespace

void add_web_routes(std::vector<Route>& routes) {
  routes.push_back({Method::get, "/api/v1/session", Permission::any_role(), 0, "The caller's role and token", session});
  const auto everyone = Permission::public_access();
  routes.push_back({Method::get, "/", everyone, 0, "The dashboard (web/dist/index.html)", index});
  routes.push_back({Method::get, "/assets/{file}", everyone, 0, "The dashboard's built assets", asset});
  routes.push_back({Method::get, "/{file}", everyone, 0, "The dashboard's top-level files", top_file});
}

}  // namespace rotary::api

// The dashboard's files through the router: content types, caching, gzip, and
// nothing outside the directory; the caller's session.
#include <filesystem>
#include <fstream>

#include "server/api/web_root.hpp"
#include "tests/unit/api/api_fixture.hpp"

using namespace rotary;
namespace fs = std::filesystem;

namespace {

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

class WebRoutes : public test::ApiFixture {
 protected:
  WebRoutes() : root_(fs::temp_directory_path() / ("rotary-web-" + std::to_string(::getpid()))), web_(root_ / "dist") {
    fs::remove_all(root_);
    write(root_ / "dist" / "index.html", "<!doctype html><title>Rotary</title>");
    write(root_ / "dist" / "assets" / "index-3f2a.js", "console.log('rotary');");
    write(root_ / "dist" / "assets" / "index-3f2a.js.gz", std::string("\x1f\x8b fake gzip", 12));
    write(root_ / "dist" / "assets" / "index-77aa.css", "body{margin:0}");
    write(root_ / "dist" / ".env", "SECRET=1");
    write(root_ / "secret.txt", "outside");
    fs::create_symlink(root_ / "secret.txt", root_ / "dist" / "assets" / "leak.js");
    services_.web = &web_;
  }
  ~WebRoutes() override { fs::remove_all(root_); }

  api::Response fetch(const std::string& target, const std::vector<api::Header>& headers = {}) {
    api::Request req;
    req.method = api::Method::get;
    req.target = target;
    req.request_id = "web-1";
    req.headers = headers;
    return router_.handle(req);
  }
  static std::string header(const api::Response& r, const std::string& name) {
    for (const auto& h : r.headers) {
      if (h.name == name) return h.value;
    }
    return "";
  }

  fs::path root_;
  api::WebRoot web_;
};

}  // namespace

TEST_F(WebRoutes, ServesThePageAndItsAssetsWithTypesAndCaching) {
  const auto page = fetch("/");
  ASSERT_EQ(page.status, 200) << page.body;
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(page.body, "<!doctype html><title>Rotary</title>");
  EXPECT_EQ(header(page, "cache-control"), "no-cache");  // revalidated: it names the current assets
  EXPECT_NE(header(page, "content-security-policy").find("default-src 'self'"), std::string::npos);
  const std::string etag = header(page, "etag");
  ASSERT_FALSE(etag.empty());
  const auto again = fetch("/", {{"if-none-match", etag}});
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
  EXPECT_EQ(fetch("/index.html").body, page.body);

  const auto js = fetch("/assets/index-3f2a.js");
  ASSERT_EQ(js.status, 200);
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(header(js, "cache-control"), "public, max-age=31536000, immutable");
  EXPECT_EQ(header(js, "content-encoding"), "");
  EXPECT_EQ(js.body, "console.log('rotary');");
  const auto gz = fetch("/assets/index-3f2a.js", {{"accept-encoding", "gzip, deflate, br"}});
  EXPECT_EQ(header(gz, "content-encoding"), "gzip");
  EXPECT_EQ(gz.body, std::string("\x1f\x8b fake gzip", 12));
  EXPECT_NE(header(gz, "etag"), header(js, "etag"));  // two representations, two tags
  EXPECT_EQ(header(gz, "vary"), "accept-encoding");
  EXPECT_EQ(fetch("/assets/index-77aa.css").content_type, "text/css; charset=utf-8");
}

TEST_F(WebRoutes, NothingOutsideTheDirectoryIsServed) {
  for (const char* target :
       {"/.env", "/assets/leak.js", "/%2e%2e/secret.txt", "/..%2fsecret.txt", "/assets/../../secret.txt",
        "/assets/%2e%2e/%2e%2e/secret.txt", "/assets/sub/x.js", "/secret.txt", "/assets/.%2e/index.html"}) {
    const auto r = fetch(target);
    EXPECT_TRUE(r.status == 404 || r.status == 400) << target << " gave " << r.status;
    EXPECT_EQ(r.body.find("outside"), std::string::npos) << target;
    EXPECT_EQ(r.body.find("SECRET"), std::string::npos) << target;
  }
  // The API's own paths are not shadowed by the files' catch-all.
  EXPECT_EQ(fetch("/api/v1/health").status, 200);
}

TEST_F(WebRoutes, AnUnbuiltDashboardSaysHowToBuildIt) {
  const api::WebRoot empty(root_ / "nothing-here");
  services_.web = &empty;
  const auto r = fetch("/");
  expect_problem(r, 404);
  EXPECT_NE(json_of(r).at("detail").as_string().find("npm run build"), std::string::npos);
}

TEST_F(WebRoutes, TheSessionNamesTheCallersRole) {
  for (auto role : {store::Role::admin, store::Role::operator_, store::Role::engineer}) {
    const auto r = get("/api/v1/session", role);
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(json_of(r).at("role").as_string(), store::role_name(role));
    EXPECT_GT(json_of(r).at("token_id").as_int64(), 0);
  }
  expect_problem(get("/api/v1/session", std::nullopt), 401);
}

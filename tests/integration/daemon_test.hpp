#pragma once
// A fixture with a running rotaryd and clients for each role.
#include <gtest/gtest.h>

#include <boost/json/parse.hpp>

#include <memory>

#include "tests/support/daemon_process.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/client/http_client.hpp"

namespace rotary::test {

class DaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<TempDir>("rotaryd-it");
    data_ = dir_->path() / "var";
    daemon_ = std::make_unique<DaemonProcess>(data_);
    daemon_->start();
  }
  void TearDown() override {
    if (daemon_ && daemon_->running()) {
      daemon_->signal(SIGTERM);
      EXPECT_EQ(daemon_->wait(), 0) << daemon_->output();
    }
  }

  client::HttpClient client(const std::string& role) {
    client::HttpClient c(daemon_->url());
    if (!role.empty()) c.set_bearer_token(daemon_->token(role));
    return c;
  }

  static boost::json::value json_of(const client::HttpResponse& r) { return boost::json::parse(r.body); }

  static void expect_problem(const client::HttpResponse& r, int status, const std::string& what = "") {
    EXPECT_EQ(r.status, status) << what << "\n" << r.body;
    EXPECT_EQ(r.header("content-type").value_or(""), "application/problem+json") << what;
    if (r.status == status) {
      const auto v = boost::json::parse(r.body);
      EXPECT_EQ(v.at("status").as_int64(), status) << what;
      EXPECT_TRUE(v.at("type").is_string() && v.at("title").is_string() && v.at("detail").is_string()) << what;
    }
  }

  std::int64_t create_gtm(client::HttpClient& ops) {
    const auto r = ops.post_json("/api/v1/aircraft", read_text(gtm_dir() / "aircraft.json"));
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).at("id").as_int64();
  }

  // Registers a rig (as an admin) and keeps its secret in a file of the test's, as
  // an operator would for rotary-rig-sim --secret-file.
  std::filesystem::path register_rig(const std::string& rig) {
    auto admin = client("admin");
    const auto r = admin.post_json("/api/v1/rigs", R"({"id":")" + rig + R"("})");
    EXPECT_EQ(r.status, 201) << r.body;
    const auto file = dir_->path() / (rig + ".secret");
    write_text(file, std::string(json_of(r).at("secret").as_string()) + "\n");
    return file;
  }
  static std::string secret_of(const std::filesystem::path& file) {
    auto s = read_text(file);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }

  void expect_healthy() {
    auto c = client("");
    const auto r = c.get("/api/v1/health");
    EXPECT_EQ(r.status, 200) << r.body;
  }

  std::unique_ptr<TempDir> dir_;
  std::filesystem::path data_;
  std::unique_ptr<DaemonProcess> daemon_;
};

inline std::int64_t points_stored(client::HttpClient& c) {
  const auto r = c.get("/metrics");
  const std::string key = "\nrotary_points_stored ";
  const auto pos = r.body.find(key);
  if (pos == std::string::npos) return -1;
  return std::stoll(r.body.substr(pos + key.size()));
}

}  // namespace rotary::test

#pragma once
// The trainer session tests' shared part (issue 17, docs/TRAINER_SESSIONS.md): the
// real rotaryd and real WebSockets, the helpers that read the sockets' messages, and
// the two fixtures.
//
// TrainerSessionTest: one daemon serves the suite (the TA-4J and Table A2 stored
// once); every test ends the sessions it left live, so that the next one starts with
// none. TrainerSessionStopTest: a daemon of each test's own, for what could keep a
// daemon from stopping (watchers, a session that cannot be kept).
//
// The tests: test_trainer_session_tickets.cpp (tickets and the upgrade, the limit of
// live sessions, a storm of bad upgrades), test_trainer_session_flight.cpp (frames,
// control frames, the end and the session kept, a card item's verdict, who may end a
// session, vanished and slow clients) and test_trainer_session_instructor.cpp (the
// instructor's watch, freeze and reset, restarts, stopping with sockets open).
#include <gtest/gtest.h>

#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "tests/integration/ws_client.hpp"
#include "tests/support/daemon_process.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/client/http_client.hpp"

namespace rotary::test::trainer_sessions {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using boost::json::object;

inline constexpr double frame_hz = 60.0;

inline double num(const boost::json::value& v) { return v.to_number<double>(); }
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A message of the socket as JSON (an object), or an empty object when it is not one.
inline object parsed(const std::string& text) {
  boost::system::error_code ec;
  auto v = boost::json::parse(text, ec);
  if (ec || !v.is_object()) return {};
  return v.as_object();
}
inline bool is_type(const object& m, std::string_view type) {
  const auto* t = m.if_contains("type");
  return t != nullptr && t->is_string() && t->as_string() == type;
}

// Messages read until one satisfies `want` (returned), the socket ends or the time
// passes (none); every message read is passed to `each` first.
inline std::optional<object> read_until(WsClient& ws, const std::function<bool(const object&)>& want,
                                        std::chrono::milliseconds timeout,
                                        const std::function<void(const object&)>& each = {}) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    const auto text = ws.read(std::max(left, 1ms));
    if (!text) return std::nullopt;
    const auto m = parsed(*text);
    if (each) each(m);
    if (want(m)) return m;
  }
  return std::nullopt;
}
inline std::optional<object> next_state(WsClient& ws, std::chrono::milliseconds timeout = 2s) {
  return read_until(
      ws, [](const object& m) { return is_type(m, "state"); }, timeout);
}

class TrainerSessionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>("rotaryd-sessions");
    daemon_ = std::make_unique<DaemonProcess>(dir_->path() / "var");
    daemon_->start();
    auto ops = http("operator");
    const auto t = ops.post_json("/api/v1/trainers", read_text(source_dir() / "data" / "trainers" / "ta4j.json"));
    ASSERT_EQ(t.status, 201) << t.body;
    trainer_ = boost::json::parse(t.body).at("id").as_int64();
    const auto c = ops.post_json("/api/v1/trainers/" + std::to_string(trainer_) + "/cards",
                                 read_text(source_dir() / "data" / "cards" / "ta4j-table-a2.json"));
    ASSERT_EQ(c.status, 201) << c.body;
    card_ = boost::json::parse(c.body).at("id").as_int64();
  }
  static void TearDownTestSuite() {
    if (daemon_ && daemon_->running()) {
      daemon_->signal(SIGTERM);
      EXPECT_EQ(daemon_->wait(), 0) << daemon_->output();
    }
    daemon_.reset();
    dir_.reset();
  }
  void SetUp() override {
    ASSERT_TRUE(daemon_ && daemon_->running()) << "rotaryd is not serving";
    ASSERT_GT(trainer_, 0);
  }
  // What a test left live is ended (by an instructor), so the next starts with none.
  void TearDown() override {
    if (!daemon_ || !daemon_->running()) return;
    auto admin = http("admin");
    for (const auto& s : live_sessions()) {
      admin.request("POST", "/api/v1/trainer-sessions/" + std::to_string(s.at("id").as_int64()) + "/end");
    }
  }

  static client::HttpClient http(const std::string& role) {
    client::HttpClient c(daemon_->url(), 10s);
    if (!role.empty()) c.set_bearer_token(daemon_->token(role));
    return c;
  }
  static client::HttpClient http_with_token(const std::string& token) {
    client::HttpClient c(daemon_->url(), 10s);
    c.set_bearer_token(token);
    return c;
  }
  static boost::json::value json_of(const client::HttpResponse& r) { return boost::json::parse(r.body); }
  static std::string path_of(std::int64_t id, const std::string& what = "") {
    return "/api/v1/trainer-sessions/" + std::to_string(id) + (what.empty() ? "" : "/" + what);
  }

  // POST /api/v1/trainer-sessions as `c`: the answer (201 expected).
  static object create(client::HttpClient& c, const object& body = {}) {
    object b = body;
    if (!b.contains("trainer_id")) b["trainer_id"] = trainer_;
    const auto r = c.post_json("/api/v1/trainer-sessions", boost::json::serialize(b));
    EXPECT_EQ(r.status, 201) << r.body;
    if (r.status != 201) return {};
    return json_of(r).as_object();
  }
  static object create(const std::string& role, const object& body = {}) {
    auto c = http(role);
    return create(c, body);
  }
  static std::int64_t id_of(const object& created) { return created.at("id").as_int64(); }
  static std::string stream_of(const object& created) { return std::string(created.at("stream").as_string()); }

  // A pilot's socket, upgraded (101) and its first state frame read.
  static std::unique_ptr<WsClient> fly(const object& created, std::optional<int> rcvbuf = std::nullopt) {
    auto ws = std::make_unique<WsClient>(daemon_->port(), rcvbuf);
    std::string body;
    const int status = ws->open(stream_of(created), &body);
    EXPECT_EQ(status, 101) << body;
    if (status == 101) {
      EXPECT_TRUE(next_state(*ws)) << "a state frame at once after the upgrade";
    }
    return ws;
  }

  static object view(std::int64_t id) {
    auto c = http("engineer");
    const auto r = c.get(path_of(id));
    EXPECT_EQ(r.status, 200) << r.body;
    return r.status == 200 ? json_of(r).as_object() : object{};
  }
  static std::vector<object> live_sessions() {
    auto c = http("engineer");
    const auto r = c.get("/api/v1/trainer-sessions");
    EXPECT_EQ(r.status, 200) << r.body;
    std::vector<object> out;
    if (r.status != 200) return out;
    const auto listed = json_of(r);
    for (const auto& s : listed.at("sessions").as_array()) out.push_back(s.as_object());
    return out;
  }
  // Until the session has ended and its end is stored (its end_reason shown), or the
  // time passes. (A view may say "ended" a moment before the record does: see
  // AnEndedSessionIsShownWithItsEndReason.)
  static object wait_ended(std::int64_t id, std::chrono::milliseconds timeout = 5s) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      auto v = view(id);
      if (v.empty() || (v.at("state") == "ended" && !v.at("end_reason").is_null()) || Clock::now() > deadline) return v;
      std::this_thread::sleep_for(20ms);
    }
  }
  static object simulation(std::int64_t sid) {
    auto c = http("engineer");
    const auto r = c.get("/api/v1/simulations/" + std::to_string(sid));
    EXPECT_EQ(r.status, 200) << r.body;
    return r.status == 200 ? json_of(r).as_object() : object{};
  }
  static object wait_simulation(std::int64_t sid, std::chrono::seconds timeout = 30s) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      auto s = simulation(sid);
      if (s.empty()) return s;
      const auto& state = s.at("state").as_string();
      if ((state != "queued" && state != "running") || Clock::now() > deadline) return s;
      std::this_thread::sleep_for(20ms);
    }
  }

  static void expect_problem(const client::HttpResponse& r, int status, const std::string& what,
                             const std::string& field = "") {
    EXPECT_EQ(r.status, status) << what << "\n" << r.body;
    EXPECT_EQ(r.header("content-type").value_or(""), "application/problem+json") << what;
    if (r.status != status || field.empty()) return;
    const auto v = json_of(r);
    const auto* f = v.as_object().if_contains("field");
    ASSERT_NE(f, nullptr) << what << ": no field in " << r.body;
    EXPECT_EQ(f->as_string(), field) << what;
  }

  // An upgrade that must be refused before it happens: the HTTP status answered.
  static int refused_upgrade(const std::string& target, std::string* body = nullptr) {
    WsClient ws(daemon_->port());
    return ws.open(target, body);
  }

  inline static std::unique_ptr<TempDir> dir_;
  inline static std::unique_ptr<DaemonProcess> daemon_;
  inline static std::int64_t trainer_ = 0;
  inline static std::int64_t card_ = 0;
};

// ---------------------------------------------------------------------------------
// Stopping with sockets open: a daemon of each test's own (a stop that hangs must not
// take the suite's daemon with it), with a short grace for the requests in flight.

class TrainerSessionStopTest : public ::testing::Test {
 protected:
  static constexpr int grace_ms = 2000;
  void SetUp() override {
    dir_ = std::make_unique<TempDir>("rotaryd-session-stop");
    daemon_ = std::make_unique<DaemonProcess>(
        dir_->path() / "var", std::vector<std::string>{"--shutdown-grace-ms", std::to_string(grace_ms)});
    daemon_->start();
    auto ops = http("operator");
    const auto t = ops.post_json("/api/v1/trainers", read_text(source_dir() / "data" / "trainers" / "ta4j.json"));
    ASSERT_EQ(t.status, 201) << t.body;
    trainer_ = boost::json::parse(t.body).at("id").as_int64();
  }
  void TearDown() override {
    if (daemon_ && daemon_->running()) daemon_->kill_hard();
  }
  client::HttpClient http(const std::string& role) const {
    client::HttpClient c(daemon_->url(), 10s);
    c.set_bearer_token(daemon_->token(role));
    return c;
  }
  object create() const {
    auto c = http("engineer");
    const auto r = c.post_json("/api/v1/trainer-sessions", "{\"trainer_id\": " + std::to_string(trainer_) + "}");
    EXPECT_EQ(r.status, 201) << r.body;
    return r.status == 201 ? boost::json::parse(r.body).as_object() : object{};
  }
  std::unique_ptr<WsClient> open(const std::string& target) const {
    auto ws = std::make_unique<WsClient>(daemon_->port());
    std::string body;
    EXPECT_EQ(ws->open(target, &body), 101) << target << ": " << body;
    if (ws->is_open()) {
      EXPECT_TRUE(next_state(*ws)) << target;
    }
    return ws;
  }
  std::unique_ptr<WsClient> watch(std::int64_t id) const {
    auto ops = http("operator");
    const auto w = ops.request("POST", "/api/v1/trainer-sessions/" + std::to_string(id) + "/watch");
    EXPECT_EQ(w.status, 201) << w.body;
    if (w.status != 201) return std::make_unique<WsClient>(daemon_->port());
    return open(std::string(boost::json::parse(w.body).at("stream").as_string()));
  }
  // SIGTERM, and the daemon is expected to be gone within the grace, the sessions'
  // keeping and a margin: 2 s + 10 s (the longest the sessions' stop waits) + 3 s.
  void expect_stops_on_sigterm(const std::string& what) {
    const auto t0 = Clock::now();
    daemon_->signal(SIGTERM);
    int code = -1;
    try {
      code = daemon_->wait(std::chrono::seconds(15));
    } catch (const std::exception&) {
      ADD_FAILURE() << what << ": rotaryd did not exit within 15 s of SIGTERM (killed)";
      return;
    }
    EXPECT_EQ(code, 0) << what << "\n" << daemon_->output();
    EXPECT_LT(seconds_since(t0), grace_ms / 1000.0 + 3.0) << what << ": nothing should hold the stop past the grace";
  }

  std::unique_ptr<TempDir> dir_;
  std::unique_ptr<DaemonProcess> daemon_;
  std::int64_t trainer_ = 0;
};

}  // namespace rotary::test::trainer_sessions

// Flying the trainer in real time (issue 17, docs/TRAINER_SESSIONS.md) through the
// real rotaryd and real WebSockets: tickets checked before the upgrade, state frames
// at the frame rate, control frames applied or answered with an error frame, the end
// (closed, ended, vanished, shutdown, expired) and the session kept as a simulation
// whose request flies it again, a slow client given the newest frames, the
// instructor's watch, freeze and reset, who may end a session, the limit of live
// sessions, a storm of bad upgrades, and a restart with sessions live.
//
// TrainerSessionTest: one daemon serves the suite (the TA-4J and Table A2 stored
// once); every test ends the sessions it left live, so that the next one starts with
// none. TrainerSessionStopTest: a daemon of each test's own, for what could keep a
// daemon from stopping (watchers, a session that cannot be kept).
#include <gtest/gtest.h>

#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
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

constexpr double frame_hz = 60.0;

double num(const boost::json::value& v) { return v.to_number<double>(); }
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A message of the socket as JSON (an object), or an empty object when it is not one.
object parsed(const std::string& text) {
  boost::system::error_code ec;
  auto v = boost::json::parse(text, ec);
  if (ec || !v.is_object()) return {};
  return v.as_object();
}
bool is_type(const object& m, std::string_view type) {
  const auto* t = m.if_contains("type");
  return t != nullptr && t->is_string() && t->as_string() == type;
}

// Messages read until one satisfies `want` (returned), the socket ends or the time
// passes (none); every message read is passed to `each` first.
std::optional<object> read_until(WsClient& ws, const std::function<bool(const object&)>& want,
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
std::optional<object> next_state(WsClient& ws, std::chrono::milliseconds timeout = 2s) {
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
// Tickets and the upgrade.

TEST_F(TrainerSessionTest, WrongAndReusedTicketsAreRefusedBeforeTheUpgradeAndAPlainGetIsToldToUpgrade) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  const auto id = id_of(s);
  EXPECT_EQ(s.at("ticket_expires_in_s").as_int64(), 30);
  EXPECT_EQ(stream_of(s), path_of(id, "stream") + "?ticket=" + std::string(s.at("ticket").as_string()));
  EXPECT_EQ(num(s.at("frame_hz")), frame_hz);
  EXPECT_TRUE(s.at("card").is_null());
  EXPECT_EQ(num(s.at("start").at("ias_kt")), 150.0) << "Table A1's start";
  EXPECT_EQ(num(s.at("start").at("altitude_ft")), 30000.0);

  // A plain GET is told to upgrade (and uses nothing up).
  {
    auto c = http("");
    const auto r = c.get(stream_of(s));
    expect_problem(r, 426, "a GET without Upgrade");
    EXPECT_EQ(r.header("upgrade").value_or(""), "websocket");
  }
  std::string ticket(s.at("ticket").as_string());
  std::string wrong = ticket;
  wrong.back() = wrong.back() == '0' ? '1' : '0';
  std::string body;
  EXPECT_EQ(refused_upgrade(path_of(id, "stream") + "?ticket=" + wrong, &body), 401) << "a wrong ticket";
  EXPECT_NE(body.find("ticket"), std::string::npos) << body;
  EXPECT_EQ(refused_upgrade(path_of(id, "stream")), 401) << "no ticket";
  EXPECT_EQ(refused_upgrade(path_of(id, "stream") + "?ticket="), 401) << "an empty ticket";
  EXPECT_EQ(refused_upgrade(path_of(id, "watch") + "?ticket=" + ticket), 401) << "a pilot's ticket does not watch";
  EXPECT_EQ(view(id).at("state"), "waiting") << "refused upgrades leave the session waiting";

  // The right one opens once …
  WsClient pilot(daemon_->port());
  ASSERT_EQ(pilot.open(stream_of(s), &body), 101) << body;
  ASSERT_TRUE(next_state(pilot));
  // … and is used up.
  EXPECT_EQ(refused_upgrade(stream_of(s), &body), 401) << "a reused ticket: " << body;
  EXPECT_EQ(view(id).at("state"), "flying");

  // Another session's ticket is not this one's.
  const auto other = create("engineer");
  ASSERT_FALSE(other.empty());
  EXPECT_EQ(refused_upgrade(path_of(id, "stream") + "?ticket=" + std::string(other.at("ticket").as_string())), 401);
  // No such session.
  EXPECT_EQ(refused_upgrade(path_of(id + 1000, "stream") + "?ticket=" + ticket), 401);
  pilot.close();
}

// The longest test (the ticket's 30 s): a ticket still opens its socket a second
// before its 30 s are up, and not half a second after; the session that never
// connected ends as expired, kept as nothing.
TEST_F(TrainerSessionTest, AnExpiredTicketIsRefusedAndTheSessionThatNeverFlewEndsExpired) {
  const auto in_time = create("engineer");
  const auto late = create("engineer");
  const auto created = Clock::now();  // both tickets were given before this
  ASSERT_FALSE(in_time.empty());
  ASSERT_FALSE(late.empty());
  const auto id = id_of(late);
  std::this_thread::sleep_for(25s);
  EXPECT_EQ(view(id).at("state"), "waiting") << "the ticket lives 30 s";
  while (seconds_since(created) < 29.0) std::this_thread::sleep_for(20ms);
  {
    WsClient pilot(daemon_->port());
    std::string body;
    EXPECT_EQ(pilot.open(stream_of(in_time), &body), 101) << "a ticket 29 s old: " << body;
    pilot.close();
  }
  while (seconds_since(created) < 30.5) std::this_thread::sleep_for(20ms);
  std::string body;
  EXPECT_EQ(refused_upgrade(stream_of(late), &body), 401) << "a ticket 30.5 s old: " << body;
  const auto v = wait_ended(id, 2s);
  EXPECT_EQ(v.at("state"), "ended");
  EXPECT_EQ(v.at("end_reason"), "expired");
  EXPECT_TRUE(v.at("simulation_id").is_null()) << "it never flew: nothing to keep";
  for (const auto& live : live_sessions()) EXPECT_NE(live.at("id").as_int64(), id) << "no longer live";
}

// ---------------------------------------------------------------------------------
// Frames.

// The rate: a frame per step at 60 Hz on the server's clock. Over 2 s the count may
// miss a few frames to scheduling (a frame conflated when the reader or the stepping
// thread is late), so ±10 %; the session's own time keeps the wall clock's to the
// same tolerance. A burst of CPU elsewhere on the machine (a neighbouring test) can
// take a window: the rate must hold in one of three consecutive ones, which a wrong
// rate (30 or 120 Hz, or a frame every other step) never does.
TEST_F(TrainerSessionTest, StateFramesArriveAtTheFrameRateAndTheSessionKeepsRealTime) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());
  std::vector<object> frames;
  std::string windows;
  bool rate_held = false;
  for (int window = 0; window < 3 && !rate_held; ++window) {
    frames.clear();
    const auto t0 = Clock::now();
    while (seconds_since(t0) < 2.0) {
      auto f = next_state(*pilot);
      ASSERT_TRUE(f) << "frames stopped after " << frames.size();
      frames.push_back(std::move(*f));
    }
    const double wall = seconds_since(t0);
    const double expected = frame_hz * wall;
    rate_held = std::abs(static_cast<double>(frames.size()) - expected) <= 0.1 * expected;
    windows += " " + std::to_string(frames.size()) + " frames in " + std::to_string(wall) + " s;";
    const double span = num(frames.back().at("t_s")) - num(frames.front().at("t_s"));
    EXPECT_NEAR(span, wall, 0.1 * wall) << "the session's clock is the server's";
  }
  EXPECT_TRUE(rate_held) << frame_hz << " Hz ± 10 % in none of the windows:" << windows;
  // Every frame whole, in order, and a frame a step (1/60 s of session time).
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const auto& a = frames[i - 1];
    const auto& b = frames[i];
    ASSERT_GT(b.at("frame").as_int64(), a.at("frame").as_int64()) << i;
    EXPECT_NEAR(num(b.at("t_s")) - num(a.at("t_s")),
                static_cast<double>(b.at("frame").as_int64() - a.at("frame").as_int64()) / frame_hz, 1e-6)
        << "t_s is frame / frame_hz";
  }
  for (const char* k : {"t_s", "aoa_units", "ias_kt", "altitude_ft", "vertical_speed_ft_min", "heading_deg",
                        "pitch_deg", "bank_deg", "turn_needle", "slip_ball", "load_factor", "turns"}) {
    EXPECT_TRUE(frames.back().at(k).is_number()) << k;
  }
  EXPECT_EQ(frames.back().at("phase"), "normal") << "trimmed wings-level flight does not depart";
  EXPECT_FALSE(frames.back().at("frozen").as_bool());
  EXPECT_TRUE(frames.back().at("control_seq").is_null()) << "no control frame sent yet";
  EXPECT_NEAR(num(frames.back().at("ias_kt")), 150.0, 10.0) << "two seconds after a 150 KIAS start";
  const auto v = view(id_of(s));
  EXPECT_EQ(v.at("state"), "flying");
  EXPECT_GE(num(v.at("t_s")), num(frames.back().at("t_s")));
  pilot->close();
}

// Control frames: applied from the next frame and echoed as control_seq; bad ones
// answered with an error frame naming the field, and the session goes on unchanged.
TEST_F(TrainerSessionTest, ControlFramesAreAppliedAndEchoedAndBadOnesAreAnsweredAndIgnored) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());

  ASSERT_TRUE(pilot->send(R"({"stick_lateral": 0.25, "rudder": -0.5, "seq": 17})"));
  // Within a few frames: the frame after it arrived, plus the frames in flight.
  int frames_before = 0;
  const auto echoed = read_until(
      *pilot,
      [&](const object& m) {
        if (!is_type(m, "state")) return false;
        ++frames_before;
        return m.at("control_seq").is_int64() || m.at("control_seq").is_uint64();
      },
      2s);
  ASSERT_TRUE(echoed) << "control_seq never echoed";
  EXPECT_EQ(num(echoed->at("control_seq")), 17.0);
  EXPECT_LE(frames_before, 6) << "echoed within a few frames (100 ms)";
  EXPECT_EQ(num(echoed->at("controls").at("stick_lateral")), 0.25);
  EXPECT_EQ(num(echoed->at("controls").at("rudder")), -0.5);
  EXPECT_EQ(num(echoed->at("controls").at("trim_deg")), 0.0) << "the start's trim, kept";

  // Any member alone; the rest kept.
  ASSERT_TRUE(pilot->send(R"({"trim_deg": 2, "seq": 18})"));
  const auto trimmed = read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("control_seq")) == 18.0; }, 2s);
  ASSERT_TRUE(trimmed);
  EXPECT_EQ(num(trimmed->at("controls").at("trim_deg")), 2.0);
  EXPECT_EQ(num(trimmed->at("controls").at("rudder")), -0.5);

  struct Bad {
    std::string frame;
    std::string field;
    std::string what;
  };
  std::string padded = R"({"rudder": 0.9, "seq": 99)" + std::string(1100, ' ') + "}";
  const std::vector<Bad> bad = {
      {R"({"rudder": 1.5, "seq": 99})", "rudder", "beyond full travel"},
      {R"({"stick_longitudinal": -1.01})", "stick_longitudinal", "beyond full travel"},
      {R"({"stick_lateral": "left"})", "stick_lateral", "not a number"},
      {R"({"trim_deg": 40})", "trim_deg", "beyond the trim's travel"},
      {R"({"seq": -1})", "seq", "a negative seq"},
      {R"({"seq": 1.5})", "seq", "a fractional seq"},
      {R"({"rudder": 0.9, "flaps": 1})", "flaps", "an unknown member"},
      {"rudder full right", "", "not JSON"},
      {R"({"rudder": )", "", "JSON cut short"},
      {padded, "", "over 1 KiB"},
  };
  for (const auto& b : bad) {
    ASSERT_TRUE(pilot->send(b.frame)) << b.what;
    double last_t = -1.0;
    const auto error = read_until(
        *pilot, [](const object& m) { return is_type(m, "error"); }, 2s,
        [&](const object& m) {
          if (is_type(m, "state")) last_t = num(m.at("t_s"));
        });
    ASSERT_TRUE(error) << b.what << ": no error frame";
    EXPECT_EQ(error->at("field").as_string(), b.field) << b.what << ": " << boost::json::serialize(*error);
    EXPECT_FALSE(error->at("detail").as_string().empty()) << b.what;
    // The session goes on, its controls as they were.
    const auto after = next_state(*pilot);
    ASSERT_TRUE(after) << b.what << ": the session stopped";
    EXPECT_GT(num(after->at("t_s")), last_t) << b.what;
    EXPECT_EQ(num(after->at("control_seq")), 18.0) << b.what << ": a refused frame's seq is not applied";
    EXPECT_EQ(num(after->at("controls").at("rudder")), -0.5) << b.what;
    EXPECT_EQ(num(after->at("controls").at("stick_lateral")), 0.25) << b.what;
    EXPECT_EQ(num(after->at("controls").at("stick_longitudinal")),
              num(trimmed->at("controls").at("stick_longitudinal")))
        << b.what;
  }
  EXPECT_EQ(view(id_of(s)).at("state"), "flying");
  pilot->close();
}

// A message over 64 KiB is not a control frame at all: the socket closes with 1009.
TEST_F(TrainerSessionTest, AMessageOver64KiBClosesTheSocketWithTooBig) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());
  ASSERT_TRUE(pilot->send(std::string(65 * 1024 + 1, ' ')));
  const auto last = read_until(
      *pilot, [](const object&) { return false; }, 5s);
  EXPECT_FALSE(last);
  EXPECT_TRUE(pilot->closed()) << "the server closed the socket";
  EXPECT_EQ(pilot->close_reason().code, boost::beast::websocket::close_code::too_big);
  const auto v = wait_ended(id_of(s));
  EXPECT_EQ(v.at("state"), "ended") << "the pilot's socket is gone: the session ends";
  EXPECT_TRUE(v.at("simulation_id").is_int64()) << "it flew: kept (whatever the contract calls this end)";
}

// ---------------------------------------------------------------------------------
// The end, and the session kept.

// A CSV history: the header's columns and the rows' numbers (the phase a name).
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? columns.size() : static_cast<std::size_t>(it - columns.begin());
  }
};
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) out.push_back(field);
  return out;
}
Csv parse_csv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  if (std::getline(in, line)) csv.columns = split(line);
  while (std::getline(in, line)) {
    if (!line.empty()) csv.rows.push_back(split(line));
  }
  return csv;
}

// Closing the socket ends the session (closed) and it is kept: a completed trainer
// simulation with the trainer columns at 20 rows/s and the session in its metrics,
// whose request, POSTed again, flies the same flight.
TEST_F(TrainerSessionTest, ClosingTheSocketEndsTheSessionAndItIsKeptAsASimulationThatFliesAgain) {
  auto eng = http("engineer");
  const auto s = create(eng);
  ASSERT_FALSE(s.empty());
  const auto id = id_of(s);
  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());
  // A few inputs, each applied (echoed) before the next.
  const std::vector<std::string> inputs = {R"({"rudder": 1, "seq": 1})", R"({"stick_longitudinal": 1, "seq": 2})",
                                           R"({"stick_lateral": -0.5, "trim_deg": 3, "seq": 3})"};
  double last_t = 0.0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    ASSERT_TRUE(pilot->send(inputs[i]));
    const auto f = read_until(
        *pilot,
        [&](const object& m) {
          return is_type(m, "state") && !m.at("control_seq").is_null() &&
                 num(m.at("control_seq")) == static_cast<double>(i + 1);
        },
        2s);
    ASSERT_TRUE(f) << inputs[i];
    // Hold it a while.
    const auto held = read_until(
        *pilot, [&](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > num(f->at("t_s")) + 0.4; }, 2s);
    ASSERT_TRUE(held);
    last_t = num(held->at("t_s"));
  }
  pilot->close();
  const auto v = wait_ended(id);
  ASSERT_EQ(v.at("state"), "ended") << boost::json::serialize(v);
  EXPECT_EQ(v.at("end_reason"), "closed");
  ASSERT_TRUE(v.at("simulation_id").is_int64()) << boost::json::serialize(v);
  EXPECT_TRUE(v.at("verdict").is_null()) << "no card item";
  EXPECT_EQ(v.at("pilot").at("role"), "engineer");
  const auto sid = v.at("simulation_id").as_int64();

  const auto sim = simulation(sid);
  ASSERT_FALSE(sim.empty());
  EXPECT_EQ(sim.at("state"), "completed");
  EXPECT_EQ(sim.at("trainer_id").as_int64(), trainer_);
  const auto& metrics = sim.at("metrics");
  EXPECT_EQ(metrics.at("trainer").at("trainer_id").as_int64(), trainer_);
  EXPECT_EQ(metrics.at("session").at("id").as_int64(), id);
  EXPECT_EQ(metrics.at("session").at("end_reason"), "closed");
  EXPECT_EQ(metrics.at("session").at("resets").as_int64(), 0);
  const double flown_s = num(sim.at("request").at("duration_s"));
  EXPECT_GE(flown_s, last_t) << "the session flew at least to the last frame read";
  EXPECT_LT(flown_s, last_t + 1.0) << "and ended within a second of the close";
  // 20 rows a second, from t = 0 (and a row at the end).
  const auto rows = sim.at("rows").as_int64();
  EXPECT_NEAR(static_cast<double>(rows), 20.0 * flown_s + 1.0, 2.0);

  const auto history = eng.get("/api/v1/simulations/" + std::to_string(sid) + "/history?format=csv");
  ASSERT_EQ(history.status, 200);
  const auto csv = parse_csv(history.body);
  for (const char* c : {"t_s", "phase", "aoa_units", "ias_kt", "altitude_ft", "turn_needle", "de_deg", "dr_deg"}) {
    EXPECT_LT(csv.column(c), csv.columns.size()) << "the trainer column " << c;
  }
  ASSERT_EQ(static_cast<std::int64_t>(csv.rows.size()), rows);
  // The controls flown are in it: full right rudder is the rudder's full deflection.
  const auto dr = csv.column("dr_deg");
  double dr_max = 0.0;
  for (const auto& r : csv.rows) dr_max = std::max(dr_max, std::abs(std::stod(r[dr])));
  EXPECT_GT(dr_max, 1.0) << "the rudder moved";

  // The stored request flies the session again.
  const auto& request = sim.at("request");
  ASSERT_TRUE(request.at("controls").is_array());
  EXPECT_GE(request.at("controls").as_array().size(), 4u) << "a knot per change (and their holds)";
  const auto r = eng.post_json("/api/v1/simulations", boost::json::serialize(request));
  ASSERT_EQ(r.status, 202) << r.body;
  const auto again = wait_simulation(json_of(r).at("id").as_int64());
  ASSERT_EQ(again.at("state"), "completed") << boost::json::serialize(again.at("error"));
  const auto replay = parse_csv(
      eng.get("/api/v1/simulations/" + std::to_string(again.at("id").as_int64()) + "/history?format=csv").body);
  ASSERT_GE(replay.rows.size() + 1, csv.rows.size()) << "as long (the session's end row aside)";
  // The replay flies the session's controls frame by frame (at worst a frame late
  // where a knot's time rounds the other way): each value within what the session
  // changes from one row to the next.
  std::size_t compared = 0;
  for (const char* name :
       {"altitude_ft", "ias_kt", "alpha_deg", "phi_deg", "theta_deg", "de_deg", "da_deg", "dr_deg"}) {
    const auto j = csv.column(name);
    ASSERT_LT(j, csv.columns.size()) << name;
    ASSERT_EQ(replay.column(name), j);
    for (std::size_t i = 1; i + 1 < csv.rows.size() && i < replay.rows.size(); ++i) {
      ASSERT_EQ(replay.rows[i][0], csv.rows[i][0]) << "row " << i << ": the same times";
      const double x = std::stod(csv.rows[i][j]);
      const double change =
          std::max(std::abs(std::stod(csv.rows[i + 1][j]) - x), std::abs(x - std::stod(csv.rows[i - 1][j])));
      EXPECT_LE(std::abs(std::stod(replay.rows[i][j]) - x), change + 1e-6 * (1.0 + std::abs(x)))
          << name << " at t " << csv.rows[i][0];
      ++compared;
    }
  }
  EXPECT_GT(compared, 100u);
}

// A card item to practise (Table A2 item 3, stored with the trainer): the session
// starts at its flight's start and loading, shows the item and its technique, and
// when it ends its verdict judges the items flown on that flight — as
// POST /api/v1/simulations/{id}/card judges them on the kept simulation.
TEST_F(TrainerSessionTest, ASessionWithACardItemStartsAtItsFlightAndIsJudgedOnItsItems) {
  auto eng = http("engineer");
  const auto card = boost::json::parse(read_text(source_dir() / "data" / "cards" / "ta4j-table-a2.json"));
  const auto& flight = card.at("flights").at("classic-right");
  // Stored and listed with the trainer.
  const auto listed = eng.get("/api/v1/trainers/" + std::to_string(trainer_) + "/cards");
  ASSERT_EQ(listed.status, 200) << listed.body;
  const auto cards = json_of(listed);
  const auto& all = cards.at("cards").as_array();
  ASSERT_TRUE(std::any_of(all.begin(), all.end(), [&](const auto& c) { return c.at("id") == card_; }));

  // Refused field by field.
  const auto refused = [&](const std::string& body, const std::string& field, const std::string& what) {
    expect_problem(eng.post_json("/api/v1/trainer-sessions", body), 422, what, field);
  };
  const std::string trainer = std::to_string(trainer_);
  refused(R"({"trainer_id": )" + trainer + R"(, "card": {"card_id": )" + std::to_string(card_) + R"(, "item": "99"}})",
          "card.item", "no such item");
  refused(
      R"({"trainer_id": )" + trainer + R"(, "card": {"card_id": )" + std::to_string(card_ + 100) + R"(, "item": "3"}})",
      "card.card_id", "no such card");
  refused(R"({"trainer_id": )" + trainer + R"(, "frame_hz": 500})", "frame_hz", "frame_hz beyond 120");

  const auto s = create(eng, {{"card", {{"card_id", card_}, {"item", "3"}}}});
  ASSERT_FALSE(s.empty());
  const auto id = id_of(s);
  const auto& item = s.at("card");
  EXPECT_EQ(item.at("card_id").as_int64(), card_);
  EXPECT_EQ(item.at("item"), "3");
  EXPECT_EQ(item.at("flight"), "classic-right");
  EXPECT_EQ(item.at("test_item"), "Optimum recovery technique");
  EXPECT_EQ(item.at("checks").as_array().size(), 1u);
  EXPECT_EQ(item.at("technique").as_array().size(), flight.at("steps").as_array().size()) << "a note per step";
  EXPECT_EQ(num(s.at("start").at("trim_deg")), num(flight.at("start").at("trim_deg"))) << "the flight's start";
  EXPECT_EQ(num(s.at("start").at("ias_kt")), num(flight.at("start").at("ias_kt")));
  EXPECT_EQ(s.at("loading").at("tanks"), flight.at("loading").at("tanks")) << "the flight's loading";
  EXPECT_EQ(num(s.at("loading").at("external_fuel_lb")), num(flight.at("loading").at("external_fuel_lb")));

  // A short flight: an entry, then the recovery controls.
  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());
  ASSERT_TRUE(pilot->send(R"({"stick_longitudinal": 1, "rudder": 1, "seq": 1})"));
  ASSERT_TRUE(read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > 1.0; }, 3s));
  ASSERT_TRUE(pilot->send(R"({"stick_longitudinal": 0, "rudder": -1, "stick_lateral": 1, "seq": 2})"));
  ASSERT_TRUE(read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > 1.5; }, 3s));
  const auto ended = eng.request("POST", path_of(id, "end"));
  ASSERT_EQ(ended.status, 200) << ended.body;
  const auto v = json_of(ended);
  ASSERT_TRUE(v.at("verdict").is_object()) << ended.body;
  const auto& verdict = v.at("verdict");
  EXPECT_EQ(verdict.at("card_id").as_int64(), card_);
  EXPECT_EQ(verdict.at("item"), "3");
  EXPECT_EQ(verdict.at("flight"), "classic-right");
  std::vector<std::string> judged;
  for (const auto& i : verdict.at("items").as_array()) judged.emplace_back(i.at("id").as_string());
  EXPECT_EQ(judged, (std::vector<std::string>{"1", "1 (after the roll)", "2", "3", "3 (attitude)", "3 (dive)"}))
      << "every item flown on classic-right, in the card's order";

  // The kept simulation has the verdict too, and the card route judges the same.
  ASSERT_TRUE(v.at("simulation_id").is_int64());
  const auto sid = v.at("simulation_id").as_int64();
  const auto sim = simulation(sid);
  EXPECT_EQ(sim.at("metrics").at("session").at("verdict"), verdict);
  boost::json::array items;
  for (const auto& i : card.at("items").as_array()) {
    if (i.at("flight") != "classic-right") continue;
    auto o = i.as_object();
    o.erase("flight");
    items.push_back(std::move(o));
  }
  const auto judged_again = eng.post_json("/api/v1/simulations/" + std::to_string(sid) + "/card",
                                          boost::json::serialize(object{{"name", card.at("name")}, {"items", items}}));
  ASSERT_EQ(judged_again.status, 200) << judged_again.body;
  const auto again = json_of(judged_again);
  EXPECT_EQ(again.at("items"), verdict.at("items")) << "the same items, checks and measurements";
  EXPECT_EQ(again.at("passed"), verdict.at("passed"));
  EXPECT_EQ(again.at("checks_passed"), verdict.at("checks_passed"));
}

// A client that polls GET …/{id} to learn how the session ended: a view that says
// "ended" says how (end_reason) and, for a session that flew, what it was kept as.
TEST_F(TrainerSessionTest, AnEndedSessionIsShownWithItsEndReason) {
  auto eng = http("engineer");
  int polled = 0;
  int without_reason = 0;
  std::string example;
  for (int attempt = 0; attempt < 3 && without_reason == 0; ++attempt) {
    const auto s = create(eng);
    ASSERT_FALSE(s.empty());
    const auto id = id_of(s);
    auto pilot = fly(s);
    ASSERT_TRUE(pilot->is_open());
    ASSERT_TRUE(read_until(
        *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > 1.0; }, 3s));
    pilot->close();
    const auto deadline = Clock::now() + 3s;
    while (Clock::now() < deadline) {
      const auto r = eng.get(path_of(id));
      ASSERT_EQ(r.status, 200);
      ++polled;
      const auto v = json_of(r);
      if (v.at("state") != "ended") continue;
      if (v.at("end_reason").is_null() || v.at("simulation_id").is_null()) {
        ++without_reason;
        example = r.body;
        continue;
      }
      break;
    }
  }
  EXPECT_EQ(without_reason, 0) << "of " << polled << " views, e.g. " << example;
}

// POST …/end: its pilot (200, the session as stored, with its simulation) or an
// instructor; not another engineer (403); not twice (409). The pilot's socket hears
// the end frame, then the close (1000).
TEST_F(TrainerSessionTest, ASessionIsEndedByItsPilotOrAnInstructorNotByAnotherEngineerAndOnce) {
  auto admin = http("admin");
  const auto t = admin.post_json("/api/v1/tokens", R"({"role": "engineer", "name": "second engineer"})");
  ASSERT_EQ(t.status, 201) << t.body;
  auto other = http_with_token(std::string(json_of(t).at("token").as_string()));
  auto eng = http("engineer");

  const auto s = create(eng);
  ASSERT_FALSE(s.empty());
  const auto id = id_of(s);
  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());
  ASSERT_TRUE(read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > 0.5; }, 2s));

  expect_problem(other.request("POST", path_of(id, "end")), 403, "another engineer ends the session");
  EXPECT_EQ(view(id).at("state"), "flying") << "the refused end changed nothing";

  const auto ended = eng.request("POST", path_of(id, "end"));
  ASSERT_EQ(ended.status, 200) << ended.body;
  const auto v = json_of(ended);
  EXPECT_EQ(v.at("state"), "ended") << "answered once stored";
  EXPECT_EQ(v.at("end_reason"), "ended");
  ASSERT_TRUE(v.at("simulation_id").is_int64()) << ended.body;
  EXPECT_EQ(simulation(v.at("simulation_id").as_int64()).at("state"), "completed");

  // The pilot hears the end, then the socket closes normally.
  const auto end = read_until(
      *pilot, [](const object& m) { return is_type(m, "end"); }, 2s);
  ASSERT_TRUE(end) << "no end frame";
  EXPECT_EQ(end->at("reason"), "ended");
  EXPECT_EQ(end->at("simulation_id"), v.at("simulation_id"));
  EXPECT_FALSE(pilot->read(2s)) << "nothing after the end frame";
  EXPECT_TRUE(pilot->closed());
  EXPECT_EQ(pilot->close_reason().code, boost::beast::websocket::close_code::normal);

  expect_problem(eng.request("POST", path_of(id, "end")), 409, "ending twice");
  expect_problem(admin.request("POST", path_of(id, "end")), 409, "ending twice, as an admin");
  expect_problem(eng.request("POST", path_of(id + 1000, "end")), 404, "no such session");

  // An instructor may end someone else's (waiting) session: nothing flew, nothing kept.
  const auto waiting = create(eng);
  ASSERT_FALSE(waiting.empty());
  expect_problem(other.request("POST", path_of(id_of(waiting), "end")), 403, "another engineer, a waiting session");
  auto ops = http("operator");
  const auto by_instructor = ops.request("POST", path_of(id_of(waiting), "end"));
  ASSERT_EQ(by_instructor.status, 200) << by_instructor.body;
  EXPECT_EQ(json_of(by_instructor).at("end_reason"), "ended");
  EXPECT_TRUE(json_of(by_instructor).at("simulation_id").is_null()) << "it never flew";
  // And an engineer cannot end an admin's.
  const auto admins = create(admin);
  ASSERT_FALSE(admins.empty());
  expect_problem(eng.request("POST", path_of(id_of(admins), "end")), 403, "an engineer ends an admin's session");
}

// A client that stops answering (its socket open, never read again: no pongs) is
// gone within 5 s: the session ends as vanished and, having flown, is kept.
TEST_F(TrainerSessionTest, AClientThatStopsAnsweringIsEndedAsVanishedWithinFiveSeconds) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  const auto id = id_of(s);
  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());
  ASSERT_TRUE(read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > 0.3; }, 2s));
  const auto silent = Clock::now();  // from here the client neither reads nor sends
  object v;
  for (;;) {
    v = view(id);
    if (v.empty() || !v.at("end_reason").is_null() || seconds_since(silent) > 10.0) break;
    std::this_thread::sleep_for(50ms);
  }
  const double gone_after = seconds_since(silent);
  ASSERT_EQ(v.at("state"), "ended") << "still " << boost::json::serialize(v.at("state")) << " after " << gone_after
                                    << " s";
  EXPECT_EQ(v.at("end_reason"), "vanished");
  // Within 5 s of its last answer, and the keeping (a database write) on top.
  EXPECT_LE(gone_after, 5.0 + 1.0);
  EXPECT_TRUE(v.at("simulation_id").is_int64()) << "it flew: kept";
  pilot->drop();
}

// A client that stops reading for 2 s (it goes on sending controls) then reads again
// gets the newest frames, not the 120 frames of those 2 s queued: the frames it reads
// before one from the present are few. Its socket's receive buffer is kept small so
// that the kernel's own queue of unread bytes (the client's side) holds only a few
// frames: what the test measures is the server's conflation.
TEST_F(TrainerSessionTest, ASlowClientGetsTheNewestFramesNotAQueue) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  auto pilot = fly(s, 4096);
  ASSERT_TRUE(pilot->is_open());
  const auto opened = Clock::now();  // the session's clock started at about this moment
  const auto f = read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > 0.5; }, 2s);
  ASSERT_TRUE(f);
  const double lag_before = seconds_since(opened) - num(f->at("t_s"));  // the frames' delay while reading
  const auto paused = Clock::now();
  int seq = 0;
  while (seconds_since(paused) < 2.0) {
    ASSERT_TRUE(pilot->send(R"({"rudder": 0.1, "seq": )" + std::to_string(++seq) + "}"));
    std::this_thread::sleep_for(250ms);
  }
  // Reading again: frames until one from the present (within 0.25 s of the session's
  // time now); those before it were waiting.
  const double present = seconds_since(opened) - lag_before;
  int stale = 0;
  const auto fresh = read_until(
      *pilot,
      [&](const object& m) {
        if (!is_type(m, "state")) return false;
        if (num(m.at("t_s")) >= present - 0.25) return true;
        ++stale;
        return false;
      },
      3s);
  ASSERT_TRUE(fresh) << "no frame from the present after " << stale << " old ones";
  // 2 s behind, a queue holds 2 s × 60 Hz = 120 frames; conflated, the client reads
  // the few its own small buffer and the server's socket held: allowed a quarter.
  EXPECT_LE(stale, 30) << "a queue would give about 120 (2 s × 60 Hz) old frames before the present";
  EXPECT_EQ(num(fresh->at("control_seq")), static_cast<double>(seq)) << "the latest controls, sent while not reading";
  // And from then on a frame per step again.
  const auto t0 = Clock::now();
  int frames = 0;
  while (seconds_since(t0) < 0.5) {
    ASSERT_TRUE(next_state(*pilot));
    ++frames;
  }
  EXPECT_NEAR(frames, 30, 6);
  EXPECT_EQ(view(id_of(s)).at("state"), "flying") << "a slow client is not a vanished one";
  pilot->close();
}

// ---------------------------------------------------------------------------------
// The instructor.

TEST_F(TrainerSessionTest, AnInstructorWatchesFreezesAndResetsTheSession) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  const auto id = id_of(s);
  auto eng = http("engineer");
  auto ops = http("operator");
  expect_problem(eng.request("POST", path_of(id, "watch")), 403, "an engineer may not watch");
  expect_problem(eng.post_json(path_of(id, "freeze"), R"({"frozen": true})"), 403, "an engineer may not freeze");
  expect_problem(eng.request("POST", path_of(id, "reset")), 403, "an engineer may not reset");
  expect_problem(ops.post_json(path_of(id, "freeze"), R"({"frozen": true})"), 409, "a waiting session cannot freeze");

  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());
  const auto w = ops.request("POST", path_of(id, "watch"));
  ASSERT_EQ(w.status, 201) << w.body;
  const auto watch = json_of(w);
  const std::string watch_path(watch.at("stream").as_string());
  EXPECT_EQ(watch_path, path_of(id, "watch") + "?ticket=" + std::string(watch.at("ticket").as_string()));
  EXPECT_EQ(refused_upgrade(path_of(id, "stream") + "?ticket=" + std::string(watch.at("ticket").as_string())), 401)
      << "a watcher's ticket does not fly";
  WsClient watcher(daemon_->port());
  std::string body;
  ASSERT_EQ(watcher.open(watch_path, &body), 101) << body;
  EXPECT_EQ(refused_upgrade(watch_path), 401) << "a watch ticket is one-time too";
  EXPECT_EQ(num(view(id).at("watchers")), 1.0);

  // The same frames: the pilot's and the watcher's, frame by frame, byte for byte.
  std::map<std::int64_t, std::string> seen_by_pilot;
  std::map<std::int64_t, std::string> seen_by_watcher;
  const auto t0 = Clock::now();
  while (seconds_since(t0) < 1.0) {
    for (auto* ws : {pilot.get(), &watcher}) {
      const auto text = ws->read(1s);
      ASSERT_TRUE(text);
      const auto m = parsed(*text);
      if (is_type(m, "state")) (ws == &watcher ? seen_by_watcher : seen_by_pilot)[m.at("frame").as_int64()] = *text;
    }
  }
  std::size_t common = 0;
  for (const auto& [frame, text] : seen_by_watcher) {
    const auto it = seen_by_pilot.find(frame);
    if (it == seen_by_pilot.end()) continue;
    ++common;
    EXPECT_EQ(text, it->second) << "frame " << frame;
  }
  EXPECT_GE(common, 30u) << "most of a second's frames reached both";

  // The watcher's socket is read-only: its control frames are answered with an error.
  ASSERT_TRUE(watcher.send(R"({"rudder": 1, "seq": 5})"));
  const auto refused = read_until(
      watcher, [](const object& m) { return is_type(m, "error"); }, 2s);
  ASSERT_TRUE(refused) << "no error frame on the watcher's socket";
  EXPECT_NE(refused->at("detail").as_string().find("read-only"), std::string::npos);
  const auto pilots = next_state(*pilot);
  ASSERT_TRUE(pilots);
  EXPECT_TRUE(pilots->at("control_seq").is_null()) << "the watcher's controls were not applied";
  EXPECT_EQ(num(pilots->at("controls").at("rudder")), 0.0);

  // Reset before the departure: there is no spin entry yet.
  expect_problem(ops.request("POST", path_of(id, "reset")), 409, "a reset before the departure");

  // Freeze: the clock stops, the frames keep coming, frozen.
  expect_problem(ops.post_json(path_of(id, "freeze"), R"({"frozen": "yes"})"), 422, "frozen must be a boolean",
                 "frozen");
  const auto freeze_sent = Clock::now();
  const auto frozen = ops.post_json(path_of(id, "freeze"), R"({"frozen": true})");
  const auto freeze_answered = Clock::now();
  ASSERT_EQ(frozen.status, 200) << frozen.body;
  EXPECT_TRUE(json_of(frozen).at("frozen").as_bool());
  const auto first_frozen = read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && m.at("frozen").as_bool(); }, 1s);
  ASSERT_TRUE(first_frozen);
  const double t_frozen = num(first_frozen->at("t_s"));
  int frozen_frames = 0;
  const auto f0 = Clock::now();
  while (seconds_since(f0) < 1.0) {
    const auto m = next_state(*pilot);
    ASSERT_TRUE(m) << "frames stop while frozen";
    ++frozen_frames;
    EXPECT_TRUE(m->at("frozen").as_bool());
    EXPECT_EQ(num(m->at("t_s")), t_frozen) << "the clock stopped";
  }
  EXPECT_GE(frozen_frames, 45) << "frames keep coming at about the frame rate while frozen";
  // (The watcher has not been read for that second: its frames waiting are read
  // through.)
  const auto watched = read_until(
      watcher, [](const object& m) { return is_type(m, "state") && m.at("frozen").as_bool(); }, 3s);
  ASSERT_TRUE(watched) << "the watcher sees it frozen too";
  EXPECT_EQ(num(watched->at("t_s")), t_frozen);

  // Unfreeze: it resumes where it stopped, not with the frozen second caught up.
  const auto unfreeze_sent = Clock::now();
  const auto thawed = ops.post_json(path_of(id, "freeze"), R"({"frozen": false})");
  const auto unfreeze_answered = Clock::now();
  ASSERT_EQ(thawed.status, 200) << thawed.body;
  EXPECT_FALSE(json_of(thawed).at("frozen").as_bool());
  const auto resumed = read_until(
      *pilot, [&](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > t_frozen; }, 1s);
  ASSERT_TRUE(resumed);
  EXPECT_FALSE(resumed->at("frozen").as_bool());
  EXPECT_LE(num(resumed->at("t_s")) - t_frozen, 0.15) << "no jump over the frozen time";
  const auto later = read_until(
      *pilot, [&](const object& m) { return is_type(m, "state") && num(m.at("t_s")) >= t_frozen + 0.5; }, 2s);
  ASSERT_TRUE(later) << "the clock goes on after the unfreeze";

  // After a departure, a reset goes back to the spin's entry.
  ASSERT_TRUE(pilot->send(R"({"stick_longitudinal": 1, "rudder": 1, "seq": 1})"));
  const auto departed = read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && m.at("phase") != "normal"; }, 15s);
  ASSERT_TRUE(departed) << "full aft stick and full rudder depart";
  ASSERT_TRUE(pilot->send(R"({"stick_longitudinal": 0, "rudder": -1, "stick_lateral": 1, "seq": 2})"));
  ASSERT_TRUE(read_until(
      *pilot,
      [](const object& m) {
        return is_type(m, "state") && !m.at("control_seq").is_null() && num(m.at("control_seq")) == 2.0;
      },
      2s));
  const auto reset = ops.request("POST", path_of(id, "reset"));
  ASSERT_EQ(reset.status, 200) << reset.body;
  // Frames sent before the reset may still be on their way: the first with the
  // entry's controls is the reset's.
  const auto at_entry = read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("controls").at("rudder")) == 1.0; }, 1s);
  ASSERT_TRUE(at_entry) << "the entry's controls (full right rudder) again";
  EXPECT_EQ(at_entry->at("phase"), "entry");
  EXPECT_EQ(num(at_entry->at("controls").at("stick_longitudinal")), 1.0);
  EXPECT_EQ(num(at_entry->at("control_seq")), 2.0) << "the last control frame applied is still the last";
  EXPECT_GE(num(at_entry->at("t_s")), num(departed->at("t_s"))) << "the clock goes on";
  // A while on from the entry before the end (a session ended at once after a reset
  // is another test's: ASessionEndedRightAfterAResetIsKeptAndReleased).
  ASSERT_TRUE(read_until(
      *pilot, [&](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > num(at_entry->at("t_s")) + 0.3; },
      2s));

  pilot->close();
  const auto v = wait_ended(id);
  ASSERT_TRUE(v.at("simulation_id").is_int64());
  const auto kept = simulation(v.at("simulation_id").as_int64());
  const auto& session = kept.at("metrics").at("session");
  EXPECT_EQ(session.at("resets").as_int64(), 1);
  // Frozen from the freeze to the unfreeze, each applied while its request was out.
  const auto secs = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  EXPECT_GE(num(session.at("frozen_s")), secs(unfreeze_sent - freeze_answered) - 1e-3);
  EXPECT_LE(num(session.at("frozen_s")), secs(unfreeze_answered - freeze_sent) + 1e-3);
  // The watcher hears the end.
  const auto end = read_until(
      watcher, [](const object& m) { return is_type(m, "end"); }, 3s);
  ASSERT_TRUE(end) << "the watcher is told the session ended";
  EXPECT_EQ(end->at("reason"), "closed");
}

// ---------------------------------------------------------------------------------
// Limits.

TEST_F(TrainerSessionTest, AtMostSixteenSessionsAreLiveAtOnce) {
  auto eng = http("engineer");
  const auto already = live_sessions().size();
  EXPECT_EQ(already, 0u) << "the tests before left sessions live";
  std::vector<std::int64_t> ids;
  for (std::size_t i = already; i < 16; ++i) {
    const auto s = create(eng);
    ASSERT_FALSE(s.empty()) << "session " << i + 1;
    ids.push_back(id_of(s));
  }
  const auto r = eng.post_json("/api/v1/trainer-sessions", "{\"trainer_id\": " + std::to_string(trainer_) + "}");
  expect_problem(r, 429, "a 17th live session");
  EXPECT_EQ(live_sessions().size(), 16u) << "the refused one is not live";
  // One ends: there is room again.
  ASSERT_FALSE(ids.empty());
  ASSERT_EQ(http("admin").request("POST", path_of(ids.front(), "end")).status, 200);
  EXPECT_FALSE(create(eng).empty()) << "a place freed by an end is taken again";
}

// 300 upgrades with bad tickets from 30 clients at once, while the health route is
// asked every 20 ms: every upgrade is refused (401) and every health answer comes
// within 2 s (a starvation check, not a benchmark).
TEST_F(TrainerSessionTest, AStormOfBadUpgradesIsRefusedWhileTheDaemonKeepsAnswering) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  const auto id = id_of(s);
  std::atomic<bool> storming{true};
  std::atomic<int> health_checks{0};
  std::atomic<int> health_failures{0};
  std::atomic<double> slowest{0.0};
  std::thread health([&] {
    auto c = http("");
    while (storming) {
      const auto t0 = Clock::now();
      int status = 0;
      try {
        status = c.get("/api/v1/health").status;
      } catch (const std::exception&) {
        status = -1;
      }
      const double took = seconds_since(t0);
      if (took > slowest) slowest = took;
      if (status != 200 || took > 2.0) ++health_failures;
      ++health_checks;
      std::this_thread::sleep_for(20ms);
    }
  });
  std::atomic<int> refused{0};
  std::atomic<int> upgraded{0};
  std::atomic<int> other{0};
  std::vector<std::thread> clients;
  for (int t = 0; t < 30; ++t) {
    clients.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i) {
        try {
          WsClient ws(daemon_->port());
          const int status =
              ws.open(path_of(id, "stream") + "?ticket=" + std::to_string(t) + "-" + std::to_string(i) + "-bad");
          if (status == 401) {
            ++refused;
          } else if (status == 101) {
            ++upgraded;
          } else {
            ++other;
          }
        } catch (const std::exception&) {
          ++other;
        }
      }
    });
  }
  for (auto& c : clients) c.join();
  storming = false;
  health.join();
  EXPECT_EQ(refused.load(), 300);
  EXPECT_EQ(upgraded.load(), 0);
  EXPECT_EQ(other.load(), 0) << "every bad upgrade gets its 401";
  EXPECT_GT(health_checks.load(), 0);
  EXPECT_EQ(health_failures.load(), 0) << "of " << health_checks.load() << "; the slowest took " << slowest.load()
                                       << " s";
  // The session's own ticket still opens it.
  auto pilot = fly(s);
  EXPECT_TRUE(pilot->is_open());
  pilot->close();
}

// ---------------------------------------------------------------------------------
// Restarts. Last: they restart the suite's daemon.

// A daemon stopped (SIGTERM) with sessions live ends them as shutdown: the one that
// flew is kept, the waiting one has nothing to keep; the pilot's socket is closed.
TEST_F(TrainerSessionTest, RestartEndsLiveSessionsAsShutdownAndKeepsTheOneThatFlew) {
  const auto flying = create("engineer");
  const auto waiting = create("engineer");
  ASSERT_FALSE(flying.empty());
  ASSERT_FALSE(waiting.empty());
  auto pilot = fly(flying);
  ASSERT_TRUE(pilot->is_open());
  ASSERT_TRUE(pilot->send(R"({"rudder": 1, "seq": 1})"));
  ASSERT_TRUE(read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > 1.0; }, 3s));

  daemon_->signal(SIGTERM);
  // The socket ends with the daemon (an end frame first, if the daemon could send it).
  std::optional<object> end;
  read_until(
      *pilot, [](const object&) { return false; }, 10s,
      [&](const object& m) {
        if (is_type(m, "end")) end = m;
      });
  EXPECT_FALSE(pilot->is_open()) << "the daemon closed the pilot's socket";
  if (end) {
    EXPECT_EQ(end->at("reason"), "shutdown");
  }
  ASSERT_EQ(daemon_->wait(), 0) << daemon_->output();
  daemon_->start();

  const auto a = view(id_of(flying));
  EXPECT_EQ(a.at("state"), "ended");
  EXPECT_EQ(a.at("end_reason"), "shutdown");
  ASSERT_TRUE(a.at("simulation_id").is_int64()) << "it flew: kept before the daemon stopped";
  const auto sim = simulation(a.at("simulation_id").as_int64());
  EXPECT_EQ(sim.at("state"), "completed");
  EXPECT_EQ(sim.at("metrics").at("session").at("end_reason"), "shutdown");
  EXPECT_GE(num(sim.at("request").at("duration_s")), 1.0);
  const auto b = view(id_of(waiting));
  EXPECT_EQ(b.at("state"), "ended");
  EXPECT_EQ(b.at("end_reason"), "shutdown");
  EXPECT_TRUE(b.at("simulation_id").is_null()) << "it never flew";
  EXPECT_TRUE(live_sessions().empty());
  EXPECT_EQ(refused_upgrade(stream_of(waiting)), 401) << "its ticket died with it";
}

// A daemon killed (no chance to keep anything) with a session flying: at the next
// start the session is ended as shutdown.
TEST_F(TrainerSessionTest, RestartAfterAKillEndsTheSessionLeftFlyingAsShutdown) {
  const auto s = create("engineer");
  ASSERT_FALSE(s.empty());
  auto pilot = fly(s);
  ASSERT_TRUE(pilot->is_open());
  ASSERT_TRUE(read_until(
      *pilot, [](const object& m) { return is_type(m, "state") && num(m.at("t_s")) > 0.3; }, 2s));
  // Its record says flying once the keeping thread has stored that; either way the
  // next start ends what is not ended.
  std::this_thread::sleep_for(200ms);
  daemon_->kill_hard();
  pilot->drop();
  daemon_->start();
  const auto v = view(id_of(s));
  EXPECT_EQ(v.at("state"), "ended");
  EXPECT_EQ(v.at("end_reason"), "shutdown");
  EXPECT_TRUE(v.at("simulation_id").is_null()) << "a killed daemon kept nothing";
  EXPECT_TRUE(live_sessions().empty());
}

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

TEST_F(TrainerSessionStopTest, ADaemonWithAPilotAndAWatcherConnectedStopsOnSigterm) {
  const auto s = create();
  ASSERT_FALSE(s.empty());
  auto pilot = open(std::string(s.at("stream").as_string()));
  ASSERT_TRUE(pilot->is_open());
  auto watcher = watch(s.at("id").as_int64());
  ASSERT_TRUE(watcher->is_open());
  expect_stops_on_sigterm("a pilot and a watcher connected");
}

TEST_F(TrainerSessionStopTest, AWatcherThatLeftDoesNotHoldTheDaemonAtItsStop) {
  const auto s = create();
  ASSERT_FALSE(s.empty());
  const auto id = s.at("id").as_int64();
  auto pilot = open(std::string(s.at("stream").as_string()));
  ASSERT_TRUE(pilot->is_open());
  auto watcher = watch(id);
  ASSERT_TRUE(watcher->is_open());
  watcher->close();  // the instructor leaves; the session goes on
  ASSERT_TRUE(next_state(*pilot));
  pilot->close();
  // The session ends and is kept; then the daemon stops.
  auto c = http("engineer");
  const auto deadline = Clock::now() + 5s;
  boost::json::value v;
  while (Clock::now() < deadline) {
    v = boost::json::parse(c.get("/api/v1/trainer-sessions/" + std::to_string(id)).body);
    if (!v.at("end_reason").is_null()) break;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(v.at("end_reason"), "closed");
  expect_stops_on_sigterm("after a watcher left");
}

// An instructor who watches and leaves, again and again: each watcher that leaves is
// let go. The daemon takes 512 HTTP connections at once (its listener's limit), so
// 600 watchers come and go and a new connection is still answered after them.
TEST_F(TrainerSessionStopTest, WatchersThatLeaveAreLetGo) {
  const auto s = create();
  ASSERT_FALSE(s.empty());
  const auto id = s.at("id").as_int64();
  auto pilot = open(std::string(s.at("stream").as_string()));
  ASSERT_TRUE(pilot->is_open());
  // The pilot goes on reading (and answering the pings) meanwhile.
  std::atomic<bool> watching{true};
  std::thread pilot_reader([&] {
    while (watching && pilot->read(1s)) {
    }
  });
  auto ops = http("operator");
  int watched = 0;
  for (int i = 0; i < 600; ++i) {
    const auto w = ops.request("POST", "/api/v1/trainer-sessions/" + std::to_string(id) + "/watch");
    ASSERT_EQ(w.status, 201) << "watcher " << i + 1 << ": " << w.body;
    WsClient watcher(daemon_->port());
    const int status = watcher.open(std::string(boost::json::parse(w.body).at("stream").as_string()));
    if (status != 101) {
      ADD_FAILURE() << "watcher " << i + 1 << " was not let in (" << status << ") after " << watched
                    << " came and went";
      break;
    }
    if (i < 3) {
      ASSERT_TRUE(next_state(watcher)) << "watcher " << i + 1 << " watches";
    }
    watcher.close();
    ++watched;
  }
  watching = false;
  pilot_reader.join();
  EXPECT_EQ(watched, 600);
  // A new connection is still taken and answered.
  int health = 0;
  try {
    client::HttpClient fresh(daemon_->url(), 5s);
    health = fresh.get("/api/v1/health").status;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "a new connection after the watchers left: " << e.what();
  }
  EXPECT_EQ(health, 200);
  EXPECT_EQ(boost::json::parse(ops.get("/api/v1/trainer-sessions/" + std::to_string(id)).body).at("watchers"), 0)
      << "none watching now";
  // Kept for the pilot's part: the session goes on.
  EXPECT_TRUE(next_state(*pilot));
}

// Depart and, at once, freeze (the history's rows are every third frame: whether the
// departure's frame was one of them is up to the timing), reset to the entry and end:
// the session has flown and must be kept, its end answered once stored, its pilot
// told. Tried a few times: the departure falls between two rows two times in three.
TEST_F(TrainerSessionStopTest, ASessionEndedRightAfterAResetIsKeptAndReleased) {
  auto ops = http("operator");
  auto eng = http("engineer");
  for (int attempt = 0; attempt < 6; ++attempt) {
    const auto s = create();
    ASSERT_FALSE(s.empty());
    const auto id = s.at("id").as_int64();
    const std::string path = "/api/v1/trainer-sessions/" + std::to_string(id);
    auto pilot = open(std::string(s.at("stream").as_string()));
    ASSERT_TRUE(pilot->is_open());
    ASSERT_TRUE(pilot->send(R"({"stick_longitudinal": 1, "rudder": 1})"));
    ASSERT_TRUE(read_until(
        *pilot, [](const object& m) { return is_type(m, "state") && m.at("phase") != "normal"; }, 10s));
    ASSERT_EQ(ops.post_json(path + "/freeze", R"({"frozen": true})").status, 200);
    const auto reset = ops.request("POST", path + "/reset");
    ASSERT_EQ(reset.status, 200) << reset.body;
    const auto t0 = Clock::now();
    const auto ended = eng.request("POST", path + "/end");
    const double took = seconds_since(t0);
    ASSERT_EQ(ended.status, 200) << ended.body;
    const auto v = boost::json::parse(ended.body);
    EXPECT_EQ(v.at("end_reason"), "ended")
        << "attempt " << attempt + 1 << ": answered after " << took << " s: " << ended.body;
    EXPECT_TRUE(v.at("simulation_id").is_int64()) << "attempt " << attempt + 1 << ": it flew, so it is kept";
    if (HasFailure()) {
      // What is left of it: still counted live, and the pilot never told.
      std::string listed = eng.get("/api/v1/trainer-sessions").body;
      ADD_FAILURE() << "the sessions listed live afterwards: " << listed;
      EXPECT_TRUE(read_until(
          *pilot, [](const object& m) { return is_type(m, "end"); }, 1s))
          << "the pilot hears no end";
      break;
    }
  }
  expect_stops_on_sigterm("after sessions ended right after a reset");
}

}  // namespace rotary::test::trainer_sessions

// Runs through the real rotaryd: the lifecycle followed on the event stream, kill -9
// in the middle of a run and resume, rotary-rig-sim over TCP against the in-process
// rig (and waiting out a crash for the operator's resume), forged and bad rig
// streams that end only their own connection.
#include <sys/wait.h>
#include <unistd.h>

#include <boost/json/serialize.hpp>

#include <atomic>
#include <cstring>
#include <mutex>
#include <thread>

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include "acquisition/protocol.hpp"
#include "acquisition/rig_auth.hpp"
#include "tests/integration/daemon_test.hpp"

using namespace rotary;
using namespace rotary::test;
using namespace std::chrono_literals;

namespace {

// A TCP rig's exchange: hello, the proof over the welcome's nonce, then `bytes`;
// everything the daemon answers until it closes (or `timeout`).
std::string rig_exchange(std::uint16_t port, const std::string& rig, const std::string& secret,
                         const std::vector<std::uint8_t>& bytes, std::chrono::milliseconds timeout = 3000ms) {
  using namespace acquisition;
  const int fd = connect_loopback(port);
  const auto send_all = [fd](const std::vector<std::uint8_t>& b) {
    for (std::size_t off = 0; off < b.size();) {
      const ssize_t n = ::send(fd, b.data() + off, b.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return;
      off += static_cast<std::size_t>(n);
    }
  };
  send_all(encode(Hello{rig, "test"}));
  std::string out;
  bool proved = false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char buf[8192];
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) < 0) break;
    if ((p.revents & POLLIN) == 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (proved) continue;
    Decoder d;
    d.feed(std::span(reinterpret_cast<const std::uint8_t*>(out.data()), out.size()));
    if (const auto f = d.next(); f && std::holds_alternative<Welcome>(*f)) {
      auto more = encode(Auth{rig_proof(secret, rig, std::get<Welcome>(*f).nonce)});
      more.insert(more.end(), bytes.begin(), bytes.end());
      send_all(more);
      proved = true;
    }
  }
  ::close(fd);
  return out;
}

// Follows /api/v1/events on a thread of its own.
class EventLog {
 public:
  struct Entry {
    std::string type;
    boost::json::value data;
  };
  EventLog(const std::string& url, const std::string& token) : state_(std::make_shared<State>()) {
    // The thread owns the state with the log: it may outlive the log (it ends at the
    // next event or heartbeat after stop, or when the daemon goes).
    thread_ = std::thread([s = state_, url, token] {
      client::HttpClient c(url);
      c.set_bearer_token(token);
      try {
        c.stream("/api/v1/events", [&s](std::string_view chunk) {
          std::lock_guard lock(s->mutex);
          s->pending.append(chunk);
          for (std::size_t end; (end = s->pending.find("\n\n")) != std::string::npos;) {
            std::string block = s->pending.substr(0, end);
            s->pending.erase(0, end + 2);
            std::string type;
            std::string data;
            std::size_t pos = 0;
            while (pos < block.size()) {
              auto nl = block.find('\n', pos);
              if (nl == std::string::npos) nl = block.size();
              const std::string line = block.substr(pos, nl - pos);
              if (line.rfind("event: ", 0) == 0) type = line.substr(7);
              if (line.rfind("data: ", 0) == 0) data = line.substr(6);
              pos = nl + 1;
            }
            if (!type.empty()) s->events.push_back({type, boost::json::parse(data)});
          }
          return !s->stop.load();
        });
      } catch (const std::exception&) {
        // the daemon went away (kill -9): the log keeps what it had
      }
    });
  }
  ~EventLog() {
    state_->stop = true;
    thread_.detach();
  }
  std::vector<Entry> snapshot() {
    std::lock_guard lock(state_->mutex);
    return state_->events;
  }
  // Waits until `pred` holds for the events so far.
  bool wait(const std::function<bool(const std::vector<Entry>&)>& pred, std::chrono::seconds timeout = 60s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (pred(snapshot())) return true;
      std::this_thread::sleep_for(2ms);
    }
    return false;
  }
  static bool has_run_state(const std::vector<Entry>& ev, std::int64_t run, const std::string& state) {
    return std::any_of(ev.begin(), ev.end(), [&](const Entry& e) {
      return e.type == "run" && e.data.at("id").as_int64() == run && e.data.at("state").as_string() == state;
    });
  }
  static std::size_t points_of(const std::vector<Entry>& ev, std::int64_t run) {
    return static_cast<std::size_t>(std::count_if(ev.begin(), ev.end(), [&](const Entry& e) {
      return e.type == "point" && e.data.at("run_id").as_int64() == run;
    }));
  }

 private:
  struct State {
    std::mutex mutex;
    std::string pending;
    std::vector<Entry> events;
    std::atomic<bool> stop{false};
  };
  std::shared_ptr<State> state_;
  std::thread thread_;
};

class RunsTest : public DaemonTest {
 protected:
  std::int64_t configuration(client::HttpClient& ops, std::int64_t aircraft, const std::string& name) {
    const auto r = ops.post_json("/api/v1/aircraft/" + std::to_string(aircraft) + "/configurations",
                                 R"({"name":")" + name + R"(","components":["B","W","H","V"]})");
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).at("id").as_int64();
  }
  static std::string run_body(std::int64_t config, const std::string& extra) {
    return R"({"configuration_id":)" + std::to_string(config) + "," + extra + "}";
  }
  std::int64_t start(client::HttpClient& ops, const std::string& body) {
    const auto r = ops.post_json("/api/v1/runs", body);
    EXPECT_EQ(r.status, 202) << r.body;
    return json_of(r).at("id").as_int64();
  }
  boost::json::object run(client::HttpClient& c, std::int64_t id) {
    return json_of(c.get("/api/v1/runs/" + std::to_string(id))).as_object();
  }
  boost::json::object wait_state(client::HttpClient& c, std::int64_t id, const std::string& state,
                                 std::chrono::seconds timeout = 120s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      auto r = run(c, id);
      if (r.at("state").as_string() == state) return r;
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "run " << id << " is " << r.at("state") << ", not " << state << ": " << r.at("message");
        return r;
      }
      std::this_thread::sleep_for(10ms);
    }
  }
  // The coefficients of a dataset, point by point.
  std::vector<std::string> dataset_rows(client::HttpClient& c, std::int64_t dataset) {
    const auto v = json_of(c.get("/api/v1/datasets/" + std::to_string(dataset) + "/points"));
    std::vector<std::string> rows;
    for (const auto& p : v.at("points").as_array()) {
      auto o = p.as_object();
      o.erase("source");
      o.erase("measured_at");
      rows.push_back(boost::json::serialize(o));
    }
    return rows;
  }
};

// A heavy fast run: long enough to be interrupted part way.
const std::string heavy =
    R"("matrix":{"alpha_deg":[0,10,20,30,40,50,60,70],"beta_deg":[0,5],"omega_b_2v":[0,0.15,0.3]},)"
    R"("revolutions":20,"sample_rate_hz":2000,"pace":"fast","seed":42)";

}  // namespace

TEST_F(RunsTest, LifecycleFollowedOnTheEventStream) {
  auto ops = client("operator");
  const auto config = configuration(ops, create_gtm(ops), "BWHV-rotary");
  EventLog log(daemon_->url(), daemon_->token("engineer"));
  ASSERT_TRUE(log.wait([](const auto&) { return true; }, 1s));
  std::this_thread::sleep_for(200ms);  // the subscription is in place
  // Real-time pacing: one static point (spin-up, settling, a 2 s window) and the zero.
  const auto t0 = std::chrono::steady_clock::now();
  const auto paced =
      start(ops, run_body(config, R"("matrix":{"alpha_deg":[20],"beta_deg":[0],"omega_b_2v":[0]},"revolutions":4)"));
  wait_state(ops, paced, "completed");
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The zero point's 1 s window; the static point's spin-up, settling and 2 s window.
  // A fast run of the same two points takes a few milliseconds.
  EXPECT_GE(took_s, 1.0 + 1.5 + 0.5 + 2.0 - 0.1) << "a real-time point takes as long as in the tunnel";
  EXPECT_LT(took_s, 8.0);

  const auto id = start(ops, run_body(config, heavy));
  ASSERT_TRUE(log.wait([&](const auto& ev) { return EventLog::points_of(ev, id) >= 3; })) << "no point events";
  auto r = ops.request("POST", "/api/v1/runs/" + std::to_string(id) + "/abort");
  ASSERT_EQ(r.status, 200) << r.body;
  const auto aborted = json_of(r);
  EXPECT_EQ(aborted.at("state"), "aborted");
  const auto done_at_abort = aborted.at("points_done").as_int64();
  EXPECT_LT(done_at_abort, aborted.at("points_total").as_int64());
  ASSERT_TRUE(log.wait([&](const auto& ev) { return EventLog::has_run_state(ev, id, "aborted"); }));
  r = ops.request("POST", "/api/v1/runs/" + std::to_string(id) + "/resume");
  ASSERT_EQ(r.status, 202) << r.body;
  ASSERT_TRUE(log.wait([&](const auto& ev) { return EventLog::has_run_state(ev, id, "completed"); }));
  const auto ev = log.snapshot();
  EXPECT_EQ(EventLog::points_of(ev, id), static_cast<std::size_t>(aborted.at("points_total").as_int64()))
      << "every point announced once";
  // A point is announced as reduced against the opening zero; at the closing zero
  // the run is reduced again against the zero interpolated in time, and that is
  // announced too: the stored coefficients then differ from the announced ones by
  // the zero's drift, well within their uncertainty.
  const auto last = std::find_if(ev.rbegin(), ev.rend(), [&](const auto& e) {
    return e.type == "point" && e.data.at("run_id").as_int64() == id && e.data.at("kind") == "wind_on";
  });
  ASSERT_NE(last, ev.rend());
  EXPECT_TRUE(std::any_of(ev.begin(), ev.end(), [&](const auto& e) {
    return e.type == "reduced" && e.data.at("run_id").as_int64() == id;
  })) << "no reduced event at the closing zero";
  const auto stored =
      json_of(ops.get("/api/v1/datasets/" + std::to_string(run(ops, id).at("dataset_id").as_int64()) + "/points"));
  const auto& back = stored.at("points").as_array().back();
  EXPECT_NEAR(back.at("Cm").to_number<double>(), last->data.at("Cm").to_number<double>(),
              back.at("uncertainty").at("Cm").to_number<double>());
  expect_healthy();
}

TEST_F(RunsTest, KillNineMidRunThenResumeEqualsAnUninterruptedRun) {
  auto ops = client("operator");
  const auto aircraft = create_gtm(ops);
  const auto config = configuration(ops, aircraft, "BWHV-rotary");
  const auto reference_config = configuration(ops, aircraft, "BWHV-reference");
  std::vector<boost::json::value> announced;
  std::int64_t id = 0;
  {
    EventLog log(daemon_->url(), daemon_->token("engineer"));
    std::this_thread::sleep_for(200ms);
    id = start(ops, run_body(config, heavy));
    ASSERT_TRUE(log.wait([&](const auto& ev) { return EventLog::points_of(ev, id) >= 5; }));
    daemon_->kill_hard();
    for (const auto& e : log.snapshot()) {
      if (e.type == "point" && e.data.at("run_id").as_int64() == id) announced.push_back(e.data);
    }
  }
  daemon_->start();
  ops = client("operator");
  auto r = run(ops, id);
  EXPECT_EQ(r.at("state"), "interrupted");
  EXPECT_GE(r.at("points_done").as_int64(), static_cast<std::int64_t>(announced.size()))
      << "every acknowledged (announced) point survived";
  EXPECT_LT(r.at("points_done").as_int64(), r.at("points_total").as_int64());
  const auto points = json_of(ops.get("/api/v1/runs/" + std::to_string(id) + "/points"));
  for (const auto& a : announced) {
    const auto& p = points.at("points").at(static_cast<std::size_t>(a.at("seq").as_int64()));
    EXPECT_EQ(p.at("loads"), a.at("loads")) << "point " << a.at("seq");
  }
  ASSERT_EQ(ops.request("POST", "/api/v1/runs/" + std::to_string(id) + "/resume").status, 202);
  r = wait_state(ops, id, "completed");
  const auto reference = start(ops, run_body(reference_config, heavy));
  const auto ref = wait_state(ops, reference, "completed");
  const auto a = dataset_rows(ops, r.at("dataset_id").as_int64());
  const auto b = dataset_rows(ops, ref.at("dataset_id").as_int64());
  ASSERT_EQ(a.size(), 48u);
  EXPECT_EQ(a, b) << "the resumed dataset is the uninterrupted one, to the last digit";
}

TEST_F(RunsTest, RotaryRigSimOverTcpGivesTheDatasetOfTheInProcessRig) {
  auto ops = client("operator");
  const auto aircraft = create_gtm(ops);
  const auto config = configuration(ops, aircraft, "BWHV-tcp");
  const auto config_in = configuration(ops, aircraft, "BWHV-in-process");
  const std::string spec = R"("matrix":{"alpha_deg":[10,35,60],"beta_deg":[-5,5],"omega_b_2v":[-0.2,0,0.2]},)"
                           R"("revolutions":6,"sample_rate_hz":1000,"pace":"fast","seed":9)";
  const auto secret = register_rig("tunnel-rig");
  const auto external = start(ops, run_body(config, spec + R"(,"source":"external","rig":"tunnel-rig")"));
  const auto in_process = start(ops, run_body(config_in, spec));
  wait_state(ops, external, "running");
  const std::string cmd = std::string(ROTARY_RIG_SIM_PATH) + " --data-dir " + data_.string() + " --run " +
                          std::to_string(external) + " --secret-file " + secret.string() + " > " +
                          (dir_->path() / "rig-sim.out").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir_->path() / "rig-sim.out");
  const auto a = wait_state(ops, external, "completed");
  const auto b = wait_state(ops, in_process, "completed");
  EXPECT_EQ(dataset_rows(ops, a.at("dataset_id").as_int64()), dataset_rows(ops, b.at("dataset_id").as_int64()));
  // Streaming it again changes nothing: every point is acknowledged as already stored.
  ASSERT_EQ(ops.request("POST", "/api/v1/runs/" + std::to_string(external) + "/resume").status, 409);
}

TEST_F(RunsTest, RotaryRigSimWaitsOutACrashForTheOperatorsResume) {
  auto ops = client("operator");
  const auto config = configuration(ops, create_gtm(ops), "BWHV-crash");
  const auto secret = register_rig("crash-rig");
  const auto id =
      start(ops, run_body(config, R"("matrix":{"alpha_deg":[10,30,50],"beta_deg":[0],"omega_b_2v":[0,0.2]},)"
                                  R"("revolutions":6,"pace":"fast","source":"external","rig":"crash-rig")"));
  wait_state(ops, id, "running");
  daemon_->keep_ports();
  // Two points a second: the crash comes in the middle of the run.
  const std::string cmd = std::string(ROTARY_RIG_SIM_PATH) + " --data-dir " + data_.string() + " --run " +
                          std::to_string(id) + " --secret-file " + secret.string() +
                          " --points-per-s 2 --retry-s 30 --wait-resume-s 60 > " +
                          (dir_->path() / "rig-sim.out").string() + " 2>&1";
  std::atomic<int> status{-1};
  std::thread rig([&] { status = std::system(cmd.c_str()); });
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (run(ops, id).at("points_done").as_int64() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
  }
  daemon_->kill_hard();
  daemon_->start();
  ops = client("operator");
  EXPECT_EQ(run(ops, id).at("state"), "interrupted");
  std::this_thread::sleep_for(1500ms);  // the rig reconnects and is told the run is not running
  EXPECT_EQ(status.load(), -1) << "the rig waits instead of giving up";
  ASSERT_EQ(ops.request("POST", "/api/v1/runs/" + std::to_string(id) + "/resume").status, 202);
  rig.join();
  EXPECT_EQ(status.load(), 0) << read_text(dir_->path() / "rig-sim.out");
  const auto r = wait_state(ops, id, "completed");
  EXPECT_EQ(r.at("points_done").as_int64(), r.at("points_total").as_int64());
  EXPECT_NE(read_text(dir_->path() / "rig-sim.out").find("waiting up to 60 s for the operator's resume"),
            std::string::npos);
}

TEST_F(RunsTest, BadRigStreamsEndOnlyTheirOwnConnection) {
  using namespace acquisition;
  auto ops = client("operator");
  const auto config = configuration(ops, create_gtm(ops), "BWHV-rotary");
  const auto port = daemon_->acquisition_port();
  ASSERT_GT(port, 0);
  const auto good_secret = register_rig("good-rig");
  const auto tunnel_secret = secret_of(register_rig("tunnel-rig"));
  const auto error_in = [](const std::string& answer) -> std::optional<ErrorCode> {
    Decoder d;
    d.feed(std::span(reinterpret_cast<const std::uint8_t*>(answer.data()), answer.size()));
    std::optional<ErrorCode> code;
    try {
      while (auto f = d.next()) {
        if (const auto* e = std::get_if<Error>(&*f)) code = e->code;
      }
    } catch (const ProtocolError&) {
    }
    return code;
  };
  auto good = encode(PointBegin{});
  auto bad_magic = good;
  bad_magic[0] ^= 0xFF;
  auto bad_crc = good;
  bad_crc[20] ^= 0x01;
  auto bad_type = good;
  bad_type[5] = 99;
  auto absurd = good;
  const std::uint32_t huge = 0xFFFFFF00u;
  std::memcpy(absurd.data() + 8, &huge, 4);
  SampleBlock stray;
  stray.run_id = 1;
  stray.samples.assign(8, 0.0f);
  PointBegin unknown_run;
  unknown_run.run_id = 12345;
  unknown_run.sample_rate_hz = 1000;
  const struct {
    std::vector<std::uint8_t> bytes;
    std::optional<ErrorCode> code;
    const char* what;
  } cases[] = {
      {bad_crc, ErrorCode::bad_crc, "bad CRC"},
      {bad_type, ErrorCode::unknown_frame, "unknown frame type"},
      {absurd, ErrorCode::too_long, "absurd length"},
      {encode(stray), ErrorCode::unknown_point, "samples without a point"},
      {encode(unknown_run), ErrorCode::unknown_run, "a run that does not exist"},
      {std::vector<std::uint8_t>(good.begin(), good.begin() + 9), std::nullopt, "truncated frame"},
  };
  // A real run streams over its own connection meanwhile.
  const auto id = start(
      ops,
      run_body(
          config,
          R"("matrix":{"alpha_deg":[10,30,50],"beta_deg":[0],"omega_b_2v":[0,0.2]},"revolutions":6,"pace":"fast","source":"external","rig":"good-rig")"));
  wait_state(ops, id, "running");
  const std::string cmd = std::string(ROTARY_RIG_SIM_PATH) + " --data-dir " + data_.string() + " --run " +
                          std::to_string(id) + " --secret-file " + good_secret.string() + " --pace realtime > " +
                          (dir_->path() / "rig-sim.out").string() + " 2>&1 &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(error_in(raw_exchange(port, std::string(bad_magic.begin(), bad_magic.end()), 3000ms, false)),
            ErrorCode::bad_magic);
  for (const auto& c : cases) {
    EXPECT_EQ(error_in(rig_exchange(port, "tunnel-rig", tunnel_secret, c.bytes)), c.code) << c.what;
    expect_healthy();
  }
  // The attack the rig port once let through: a hello naming the good rig, and a
  // point of its run, with no proof (or a guessed one). Refused before any point.
  PointBegin forged_zero;
  forged_zero.run_id = static_cast<std::uint64_t>(id);
  forged_zero.kind = PointKind::zero;
  forged_zero.sample_rate_hz = 1000;
  const auto forged = encode(Hello{"good-rig", "forger"});
  std::vector<std::uint8_t> forged_point = forged;
  encode(forged_zero, forged_point);
  EXPECT_EQ(error_in(raw_exchange(port, std::string(forged_point.begin(), forged_point.end()), 3000ms, false)),
            ErrorCode::unauthenticated);
  EXPECT_EQ(error_in(rig_exchange(port, "good-rig", acquisition::generate_rig_secret(), encode(forged_zero))),
            ErrorCode::unauthenticated);
  EXPECT_EQ(run(ops, id).at("state"), "running") << "the good rig carries on";
  ASSERT_EQ(ops.request("POST", "/api/v1/runs/" + std::to_string(id) + "/abort").status, 200);
  std::this_thread::sleep_for(1500ms);  // the file log is flushed every second
  const auto log = read_text(data_ / "log" / "rotaryd.log");
  EXPECT_NE(log.find("refused: bad frame magic"), std::string::npos) << "the reason is logged";
  const auto audit = json_of(client("admin").get("/api/v1/audit?limit=100"));
  int refused = 0;
  int sessions = 0;
  for (const auto& e : audit.at("entries").as_array()) {
    refused += e.at("action") == "rig.refused" ? 1 : 0;
    sessions += e.at("action") == "rig.session" ? 1 : 0;
  }
  EXPECT_GE(refused, 3) << "the forged and the unauthenticated connections are audited";
  EXPECT_GE(sessions, 6) << "so is every authenticated session";
}

// The rig port over loopback: a rig proves its secret before it is heard; the
// handshake has a deadline however slowly its bytes trickle; connections that never
// authenticate cannot lock a real rig out; slots are for authenticated rigs; a rig
// in the middle of a point keeps a minimum rate; the open-point cap; the idle
// timeout; shutdown closing every connection; and the audit of each session.
#include <condition_variable>
#include <mutex>

#include "acquisition/protocol.hpp"
#include "acquisition/rig_auth.hpp"
#include "server/net/acquisition_server.hpp"
#include "tests/unit/net/net_fixture.hpp"

using namespace rotary;
using namespace std::chrono_literals;

namespace {

const std::string secret = acquisition::generate_rig_secret();

// Accepts points of run 3 (or refuses every one), and keeps the rigs it was asked about.
class RecordingSink : public runs::PointSink {
 public:
  Admission admit(const std::string& rig, const acquisition::PointBegin&) override {
    std::lock_guard lock(mutex);
    rigs.push_back(rig);
    if (refuse) return {Admission::Kind::refuse, acquisition::ErrorCode::unknown_run, "no runs in this test"};
    return {};
  }
  acquisition::Ack complete(const std::string&, runs::CompletedPoint&& p) override {
    return {3, p.begin.point, acquisition::AckStatus::stored, 1, ""};
  }
  std::mutex mutex;
  std::vector<std::string> rigs;
  bool refuse = true;
};

class Keys : public runs::RigKeys {
 public:
  std::optional<acquisition::Digest> stored_key(const std::string& rig) override {
    if (rig != "tunnel-a" && rig != "tunnel-b") return std::nullopt;
    return acquisition::stored_key(secret);
  }
};

class AcquisitionServerTest : public ::testing::Test {
 protected:
  std::unique_ptr<net::AcquisitionServer> start(const std::function<void(net::AcquisitionServerOptions&)>& tune = {}) {
    net::AcquisitionServerOptions o;
    o.listen.port = 0;
    o.listen.max_connections = 8;
    o.server_name = "rotaryd test";
    o.audit = [this](const net::RigSessionAudit& a) {
      std::lock_guard lock(audit_mutex_);
      audits_.push_back(a);
      audit_cv_.notify_all();
    };
    if (tune) tune(o);
    auto s = std::make_unique<net::AcquisitionServer>(io_.io(), sink_, keys_, o, test::null_logger());
    port_ = s->start();
    return s;
  }
  static std::vector<std::uint8_t> hello(const std::string& rig) {
    return acquisition::encode(acquisition::Hello{rig, "test rig"});
  }
  static std::vector<acquisition::Frame> frames(const test::Client& c) {
    acquisition::Decoder d;
    d.feed(std::span(reinterpret_cast<const std::uint8_t*>(c.received().data()), c.received().size()));
    std::vector<acquisition::Frame> out;
    while (auto f = d.next()) out.push_back(*f);
    return out;
  }
  // Hello, the welcome's nonce, and the proof; false if no welcome came.
  static bool authenticate(test::Client& c, const std::string& rig, const std::string& with_secret = secret) {
    c.send(hello(rig));
    const auto welcome_bytes = acquisition::encode(acquisition::Welcome{"rotaryd test", {}}).size();
    if (!c.read_at_least(welcome_bytes)) return false;
    const auto f = frames(c);
    if (f.empty()) return false;
    const auto* w = std::get_if<acquisition::Welcome>(&f.front());
    if (!w) return false;
    c.send(acquisition::encode(acquisition::Auth{acquisition::rig_proof(with_secret, rig, w->nonce)}));
    return true;
  }
  // The code of the error frame the server sent last, if it sent one.
  static std::optional<acquisition::ErrorCode> error_code(const test::Client& c) {
    const auto f = frames(c);
    if (f.empty()) return std::nullopt;
    if (const auto* e = std::get_if<acquisition::Error>(&f.back())) return e->code;
    return std::nullopt;
  }
  std::vector<net::RigSessionAudit> wait_audits(std::size_t n) {
    std::unique_lock lock(audit_mutex_);
    audit_cv_.wait_for(lock, 10s, [&] { return audits_.size() >= n; });
    return audits_;
  }
  RecordingSink sink_;
  Keys keys_;
  test::IoThread io_;
  std::uint16_t port_ = 0;
  std::mutex audit_mutex_;
  std::condition_variable audit_cv_;
  std::vector<net::RigSessionAudit> audits_;
};

acquisition::PointBegin point_begin() {
  acquisition::PointBegin b;
  b.run_id = 3;
  b.point = 1;
  b.sample_rate_hz = 1000.0;
  return b;
}

}  // namespace

TEST_F(AcquisitionServerTest, AnAuthenticatedRigIsHeardAndARefusedPointEndsTheConnection) {
  auto server = start();
  test::Client rig(port_);
  ASSERT_TRUE(authenticate(rig, "tunnel-a")) << "the welcome names the server and carries a nonce";
  rig.send(acquisition::encode(point_begin()));
  EXPECT_TRUE(rig.closed_by_server());
  EXPECT_NE(rig.received().find("no runs in this test"), std::string::npos) << "an error frame says why";
  {
    std::lock_guard lock(sink_.mutex);
    EXPECT_EQ(sink_.rigs, (std::vector<std::string>{"tunnel-a"}));
  }
  const auto audits = wait_audits(1);
  ASSERT_EQ(audits.size(), 1u);
  EXPECT_TRUE(audits[0].authenticated);
  EXPECT_EQ(audits[0].rig_id, "tunnel-a");
  EXPECT_NE(audits[0].reason.find("no runs in this test"), std::string::npos);
}

TEST_F(AcquisitionServerTest, ARigThatDoesNotProveASecretIsNeverHeard) {
  auto server = start();
  test::Client forger(port_);
  forger.send(hello("tunnel-a"));
  ASSERT_TRUE(forger.read_until("rotaryd test"));
  forger.send(acquisition::encode(point_begin()));  // a point without the proof
  EXPECT_TRUE(forger.closed_by_server());
  EXPECT_EQ(error_code(forger), acquisition::ErrorCode::unauthenticated);
  test::Client guesser(port_);
  ASSERT_TRUE(authenticate(guesser, "tunnel-a", acquisition::generate_rig_secret()));
  EXPECT_TRUE(guesser.closed_by_server());
  EXPECT_EQ(error_code(guesser), acquisition::ErrorCode::unauthenticated);
  std::lock_guard lock(sink_.mutex);
  EXPECT_TRUE(sink_.rigs.empty()) << "no point of theirs reached the run manager";
  const auto audits = wait_audits(2);
  ASSERT_EQ(audits.size(), 2u);
  for (const auto& a : audits) EXPECT_FALSE(a.authenticated) << "refusals are audited too";
}

TEST_F(AcquisitionServerTest, TheHandshakeHasADeadlineHoweverSlowlyItsBytesArrive) {
  auto server = start([](auto& o) { o.hello_timeout = 300ms; });
  test::Client slow(port_);
  const auto bytes = hello("tunnel-a");
  const auto t0 = std::chrono::steady_clock::now();
  bool closed = false;
  // One byte every 100 ms would take 2.4 s to say hello; the deadline is 300 ms.
  for (std::size_t i = 0; i < bytes.size() && !closed; ++i) {
    try {
      slow.send(std::vector<std::uint8_t>{bytes[i]});
    } catch (const boost::system::system_error&) {
      closed = true;
    }
    std::this_thread::sleep_for(100ms);
    closed = closed || std::chrono::steady_clock::now() - t0 > 1500ms;
  }
  EXPECT_TRUE(slow.closed_by_server());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(100 * bytes.size()))
      << "closed before the trickle would have ended";
}

TEST_F(AcquisitionServerTest, ConnectionsThatNeverAuthenticateCannotLockARigOut) {
  auto server = start([](auto& o) {
    o.listen.max_connections = 2;
    o.max_pending = 4;
    o.hello_timeout = 1s;  // the four left waiting go at the deadline
  });
  std::vector<std::unique_ptr<test::Client>> idle;
  for (int i = 0; i < 12; ++i) idle.push_back(std::make_unique<test::Client>(port_));
  std::this_thread::sleep_for(100ms);
  test::Client rig(port_);
  ASSERT_TRUE(authenticate(rig, "tunnel-a"));
  rig.send(acquisition::encode(point_begin()));
  EXPECT_TRUE(rig.closed_by_server());
  EXPECT_NE(rig.received().find("no runs in this test"), std::string::npos)
      << "the rig was heard: its point reached the run manager";
  int dropped = 0;
  for (auto& c : idle) dropped += c->closed_by_server() ? 1 : 0;
  EXPECT_GE(dropped, 8) << "the oldest waiting connections were given up";
}

TEST_F(AcquisitionServerTest, SlotsAreForAuthenticatedRigsAndLimited) {
  auto server = start([](auto& o) { o.listen.max_connections = 1; });
  test::Client a(port_);
  ASSERT_TRUE(authenticate(a, "tunnel-a"));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (server->authenticated_rigs() < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(server->authenticated_rigs(), 1u);
  test::Client b(port_);
  ASSERT_TRUE(authenticate(b, "tunnel-b"));
  EXPECT_TRUE(b.closed_by_server());
  EXPECT_EQ(error_code(b), acquisition::ErrorCode::busy);
  EXPECT_EQ(server->authenticated_rigs(), 1u);
}

TEST_F(AcquisitionServerTest, ARigTricklingAPointIsDisconnected) {
  sink_.refuse = false;
  auto server = start([](auto& o) {
    o.min_rate_bytes_s = 10'000;
    o.rate_window = 300ms;
  });
  test::Client rig(port_);
  ASSERT_TRUE(authenticate(rig, "tunnel-a"));
  rig.send(acquisition::encode(point_begin()));
  const auto block = acquisition::encode(acquisition::SampleBlock{3, 1, 0, 0.0, std::vector<float>(800, 0.0f)});
  bool closed = false;
  for (std::size_t i = 0; i < block.size() && i < 100 && !closed; ++i) {  // 50 bytes/s
    try {
      rig.send(std::vector<std::uint8_t>{block[i]});
    } catch (const boost::system::system_error&) {
      closed = true;
    }
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(rig.closed_by_server());
  EXPECT_EQ(error_code(rig), acquisition::ErrorCode::too_slow);
  EXPECT_NE(rig.received().find("bytes/s"), std::string::npos);
}

TEST_F(AcquisitionServerTest, AnOpenPointOverItsCapIsRefusedWithAnErrorFrame) {
  sink_.refuse = false;
  auto server = start([](auto& o) { o.max_point_bytes = 4096; });
  test::Client rig(port_);
  ASSERT_TRUE(authenticate(rig, "tunnel-a"));
  rig.send(acquisition::encode(point_begin()));
  rig.send(acquisition::encode(acquisition::SampleBlock{3, 1, 0, 0.0, std::vector<float>(8 * 256, 0.0f)}));
  EXPECT_TRUE(rig.closed_by_server());
  EXPECT_EQ(error_code(rig), acquisition::ErrorCode::point_too_large);
  EXPECT_EQ(server->open_point_bytes(), 0u) << "the refused point's memory is given back";
}

TEST_F(AcquisitionServerTest, AnIdleRigIsDisconnected) {
  auto server = start([](auto& o) { o.idle_timeout = 100ms; });
  test::Client rig(port_);
  ASSERT_TRUE(authenticate(rig, "tunnel-a"));
  EXPECT_TRUE(rig.closed_by_server()) << "closed after 100 ms of silence";
}

TEST_F(AcquisitionServerTest, ShutdownClosesEveryRigConnection) {
  auto server = start();
  test::Client a(port_);
  test::Client b(port_);
  ASSERT_TRUE(authenticate(a, "tunnel-a"));
  ASSERT_TRUE(authenticate(b, "tunnel-b"));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (server->authenticated_rigs() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  server->shutdown();
  EXPECT_TRUE(a.closed_by_server());
  EXPECT_TRUE(b.closed_by_server());
  const auto audits = wait_audits(2);
  EXPECT_EQ(audits.size(), 2u);
}

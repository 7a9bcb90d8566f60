// The rig port over loopback: a connection's bytes reach its ingest session and the
// replies come back, the shared listener's connection limit, the idle timeout, and
// shutdown closing every rig connection.
#include <mutex>

#include "acquisition/protocol.hpp"
#include "server/net/acquisition_server.hpp"
#include "tests/unit/net/net_fixture.hpp"

using namespace rotary;
using namespace std::chrono_literals;

namespace {

// Refuses every point: enough to see that a hello is welcomed and a point answered.
class RefusingSink : public runs::PointSink {
 public:
  Admission admit(const std::string& rig, const acquisition::PointBegin&) override {
    std::lock_guard lock(mutex);
    rigs.push_back(rig);
    return {Admission::Kind::refuse, acquisition::ErrorCode::unknown_run, "no runs in this test"};
  }
  acquisition::Ack complete(const std::string&, runs::CompletedPoint&&) override { return {}; }
  std::mutex mutex;
  std::vector<std::string> rigs;
};

class AcquisitionServerTest : public ::testing::Test {
 protected:
  std::unique_ptr<net::AcquisitionServer> start(std::size_t max_connections = 8,
                                                std::chrono::milliseconds idle = std::chrono::milliseconds(60'000)) {
    net::AcquisitionServerOptions o;
    o.listen.port = 0;
    o.listen.max_connections = max_connections;
    o.idle_timeout = idle;
    o.server_name = "rotaryd test";
    auto s = std::make_unique<net::AcquisitionServer>(io_.io(), sink_, o, test::null_logger());
    port_ = s->start();
    return s;
  }
  static std::vector<std::uint8_t> hello(const std::string& rig) {
    return acquisition::encode(acquisition::Hello{rig, "test rig"});
  }
  RefusingSink sink_;
  test::IoThread io_;
  std::uint16_t port_ = 0;
};

}  // namespace

TEST_F(AcquisitionServerTest, AHelloIsWelcomedAndARefusedPointEndsTheConnection) {
  auto server = start();
  test::Client rig(port_);
  rig.send(hello("tunnel-a"));
  ASSERT_TRUE(rig.read_until("rotaryd test")) << "the welcome names the server";
  acquisition::PointBegin b;
  b.run_id = 3;
  b.sample_rate_hz = 1000.0;
  rig.send(acquisition::encode(b));
  EXPECT_TRUE(rig.closed_by_server());
  EXPECT_NE(rig.received().find("no runs in this test"), std::string::npos) << "an error frame says why";
  std::lock_guard lock(sink_.mutex);
  EXPECT_EQ(sink_.rigs, (std::vector<std::string>{"tunnel-a"}));
}

TEST_F(AcquisitionServerTest, ConnectionsBeyondTheLimitAreClosedAtOnce) {
  auto server = start(1);
  test::Client first(port_);
  first.send(hello("a"));
  ASSERT_TRUE(first.read_until("rotaryd test"));
  test::Client second(port_);
  EXPECT_TRUE(second.closed_by_server());
  EXPECT_TRUE(second.received().empty());
}

TEST_F(AcquisitionServerTest, AnIdleRigIsDisconnected) {
  auto server = start(8, 100ms);
  test::Client rig(port_);
  rig.send(hello("a"));
  EXPECT_TRUE(rig.closed_by_server()) << "closed after 100 ms of silence";
}

TEST_F(AcquisitionServerTest, ShutdownClosesEveryRigConnection) {
  auto server = start();
  test::Client a(port_);
  test::Client b(port_);
  a.send(hello("a"));
  b.send(hello("b"));
  ASSERT_TRUE(a.read_until("rotaryd test"));
  ASSERT_TRUE(b.read_until("rotaryd test"));
  server->shutdown();
  EXPECT_TRUE(a.closed_by_server());
  EXPECT_TRUE(b.closed_by_server());
}

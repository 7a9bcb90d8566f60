// The HTTP front end over loopback: requests answered on the handler pool with
// keep-alive, the connection limit of the shared listener, and shutdown — a graceful
// one that ends as soon as the last connection has, and one that cancels a
// connection still mid-request when the grace period is over.
#include <atomic>

#include "server/api/auth.hpp"
#include "server/api/metrics.hpp"
#include "server/api/router.hpp"
#include "server/net/http_server.hpp"
#include "server/store/store.hpp"
#include "tests/unit/net/net_fixture.hpp"

using namespace rotary;
using namespace std::chrono_literals;

namespace {

class HttpServerTest : public ::testing::Test {
 protected:
  HttpServerTest()
      : store_({":memory:"}),
        log_(test::null_logger()),
        services_{store_, tokens_, metrics_, log_, "test"},
        router_(services_, routes()) {}

  std::vector<api::Route> routes() {
    std::vector<api::Route> r;
    r.push_back({api::Method::get, "/ok", api::Permission::public_access(), 0, "ok",
                 [this](api::Services&, const api::RouteContext&) {
                   ++handled_;
                   api::Response resp;
                   resp.content_type = "text/plain";
                   resp.body = "fine";
                   return resp;
                 }});
    return r;
  }

  std::unique_ptr<net::HttpServer> start(std::size_t max_connections = 8) {
    net::HttpServerOptions o;
    o.listen.port = 0;
    o.listen.max_connections = max_connections;
    o.handler_threads = 2;
    auto s = std::make_unique<net::HttpServer>(io_.io(), router_, o, nullptr, log_);
    port_ = s->start();
    return s;
  }

  store::Store store_;
  api::TokenRegistry tokens_;
  api::Metrics metrics_;
  std::shared_ptr<spdlog::logger> log_;
  api::Services services_;
  api::Router router_;
  test::IoThread io_;
  std::uint16_t port_ = 0;
  std::atomic<int> handled_{0};
};

const std::string get_ok = "GET /ok HTTP/1.1\r\nHost: t\r\n\r\n";

}  // namespace

TEST_F(HttpServerTest, RequestsOnOneKeptAliveConnectionAreAnswered) {
  auto server = start();
  test::Client c(port_);
  c.send(get_ok);
  ASSERT_TRUE(c.read_until("fine"));
  EXPECT_NE(c.received().find("HTTP/1.1 200"), std::string::npos);
  EXPECT_NE(c.received().find("x-request-id: "), std::string::npos) << c.received();
  c.clear();
  c.send(get_ok);
  ASSERT_TRUE(c.read_until("fine")) << "the connection is kept alive";
  EXPECT_EQ(handled_.load(), 2);
  c.send("GET /nowhere HTTP/1.1\r\nHost: t\r\n\r\n");
  ASSERT_TRUE(c.read_until("application/problem+json"));
}

TEST_F(HttpServerTest, ConnectionsBeyondTheLimitAreClosedAtOnce) {
  auto server = start(2);
  test::Client a(port_);
  test::Client b(port_);
  a.send(get_ok);
  ASSERT_TRUE(a.read_until("fine"));  // both are registered once the first has an answer
  b.send(get_ok);
  ASSERT_TRUE(b.read_until("fine"));
  test::Client refused(port_);
  EXPECT_TRUE(refused.closed_by_server());
  EXPECT_TRUE(refused.received().empty());
  a.clear();
  a.send(get_ok);
  EXPECT_TRUE(a.read_until("fine")) << "the two admitted ones still work";
}

TEST_F(HttpServerTest, AGracefulShutdownEndsWhenTheLastConnectionHas) {
  auto server = start();
  test::Client idle(port_);
  idle.send(get_ok);
  ASSERT_TRUE(idle.read_until("fine"));
  test::Done done;
  const auto t0 = std::chrono::steady_clock::now();
  server->shutdown(60s, done.callback());
  EXPECT_TRUE(idle.closed_by_server()) << "an idle keep-alive connection is closed at once";
  const auto clean = done.wait();
  ASSERT_TRUE(clean);
  EXPECT_TRUE(*clean);
  // Nowhere near the 60 s of grace: the end of the last connection says so.
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 30s);
  // No longer accepting. The port itself proves nothing: a test running beside this
  // one may bind it as soon as it is free. So a request sent there must not reach
  // this server, whether the connect fails or some other listener took it.
  const int handled = handled_.load();
  try {
    test::Client late(port_);
    late.send(get_ok);
    late.closed_by_server();
  } catch (const boost::system::system_error&) {
  }
  EXPECT_EQ(handled_.load(), handled) << "no longer accepting";
}

TEST_F(HttpServerTest, AConnectionStillMidRequestIsCancelledAfterTheGrace) {
  auto server = start();
  test::Client stalled(port_);
  stalled.send("GET /ok HTTP/1.1\r\nHost:");  // and then nothing, for less than the header timeout
  std::this_thread::sleep_for(50ms);          // read by the session: no longer idle
  test::Done done;
  server->shutdown(200ms, done.callback());
  const auto clean = done.wait();
  ASSERT_TRUE(clean);
  EXPECT_FALSE(*clean) << "it had to be cancelled";
  EXPECT_TRUE(stalled.closed_by_server());
  EXPECT_EQ(handled_.load(), 0);
}

TEST_F(HttpServerTest, AShutdownWithNoConnectionsIsDoneAtOnce) {
  auto server = start();
  test::Done done;
  server->shutdown(60s, done.callback());
  const auto clean = done.wait(5s);
  ASSERT_TRUE(clean);
  EXPECT_TRUE(*clean);
}

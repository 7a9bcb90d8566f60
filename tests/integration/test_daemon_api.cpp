// rotaryd as a user drives it: real process, real sockets, temp data directory.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <regex>
#include <sstream>
#include <thread>

#include "analysis/aircraft/coefficient_table.hpp"
#include "server/store/sqlite.hpp"
#include "tests/integration/daemon_test.hpp"

using namespace rotary;
using test::DaemonTest;

TEST_F(DaemonTest, PrintsAndWritesThePortItPicked) {
  const std::regex line("listening on http://127\\.0\\.0\\.1:([0-9]+)");
  std::smatch m;
  const std::string out = daemon_->output();
  ASSERT_TRUE(std::regex_search(out, m, line)) << out;
  EXPECT_EQ(std::stoi(m[1]), daemon_->port());
  EXPECT_NE(out.find((data_ / "tokens.json").string()), std::string::npos) << "the token file path is printed";
}

TEST_F(DaemonTest, FirstStartWritesOneTokenPerRolePrivately) {
  struct stat st {};
  ASSERT_EQ(::stat((data_ / "tokens.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600);
  for (const char* role : {"admin", "operator", "engineer"}) {
    const std::string t = daemon_->token(role);
    EXPECT_TRUE(t.starts_with("rty_")) << role;
    // The clear token appears nowhere in the database.
    EXPECT_EQ(test::read_text(data_ / "rotary.db").find(t), std::string::npos);
  }
  auto admin = client("admin");
  const auto v = json_of(admin.get("/api/v1/tokens"));
  EXPECT_EQ(v.at("tokens").as_array().size(), 3u);
}

TEST_F(DaemonTest, ImportsTheGtmTableAndExportsItExactly) {
  auto ops = client("operator");
  const auto id = create_gtm(ops);
  const std::string table = test::read_text(test::gtm_dir() / "rb_neutral.csv");
  const auto r =
      ops.request("POST", "/api/v1/aircraft/" + std::to_string(id) + "/import?config=complete", table, "text/csv");
  ASSERT_EQ(r.status, 201) << r.body;
  const auto v = json_of(r);
  const auto ds = v.at("datasets").at(0).at("id").as_int64();
  EXPECT_EQ(v.at("datasets").at(0).at("points").as_int64(), 4347);

  auto eng = client("engineer");
  EXPECT_EQ(test::points_stored(eng), 4347);
  const auto csv = eng.get("/api/v1/datasets/" + std::to_string(ds) + "/points?format=csv");
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.header("content-type").value_or(""), "text/csv; charset=utf-8");
  const auto in = analysis::parse_coefficient_table(table);
  const auto out = analysis::parse_coefficient_table(csv.body);
  ASSERT_EQ(out.rows.size(), 4347u);
  // 6 significant digits in, the same doubles out (shortest round-trip printing).
  for (std::size_t i = 0; i < in.rows.size(); ++i) {
    const auto& a = in.rows[i].point;
    const auto& b = out.rows[i].point;
    ASSERT_EQ(a.alpha_deg, b.alpha_deg);
    ASSERT_EQ(a.beta_deg, b.beta_deg);
    ASSERT_EQ(a.omega_b_2v, b.omega_b_2v);
    ASSERT_EQ(a.coefficients.as_array(), b.coefficients.as_array()) << "row " << i;
    ASSERT_EQ(a.lift_drag.c_lift, b.lift_drag.c_lift);
    ASSERT_EQ(a.lift_drag.c_drag, b.lift_drag.c_drag);
  }
  const auto ds_json = json_of(eng.get("/api/v1/datasets/" + std::to_string(ds)));
  EXPECT_EQ(ds_json.at("points").as_int64(), 4347);
  EXPECT_EQ(ds_json.at("configuration").as_string(), "complete");
}

TEST_F(DaemonTest, EveryErrorClassAnswersWithItsStatusAndProblemJson) {
  auto ops = client("operator");
  auto eng = client("engineer");
  const auto id = std::to_string(create_gtm(ops));
  expect_problem(ops.post_json("/api/v1/aircraft", "{\"name\": "), 400, "malformed JSON");
  expect_problem(ops.request("POST", "/api/v1/aircraft/" + id + "/import?config=x", "alpha_deg\n1\n", "text/csv"), 400,
                 "malformed CSV");
  expect_problem(ops.get("/api/v1/datasets/999999"), 404, "unknown dataset");
  expect_problem(ops.request("PUT", "/api/v1/aircraft", "{}", "application/json"), 405, "wrong method");
  expect_problem(ops.request("POST", "/api/v1/aircraft", "{}", "text/plain"), 415, "wrong content type");
  expect_problem(
      ops.post_json(
          "/api/v1/aircraft",
          R"({"name": "x", "reference": {"span_m": 0, "area_m2": 1, "chord_m": 1, "mrc_x_frac_chord": 0.25}})"),
      422, "bad value");
  auto anonymous = client("");
  expect_problem(anonymous.get("/api/v1/aircraft"), 401, "no token");
  expect_problem(eng.post_json("/api/v1/aircraft", "{}"), 403, "wrong role");
  // A body over the limit, sent in chunks so that no Content-Length warns the server.
  const std::string big(std::size_t{1} << 21, ' ');
  const auto chunked =
      ops.request("POST", "/api/v1/aircraft", big, "application/json", {{"transfer-encoding", "chunked"}});
  EXPECT_EQ(chunked.status, 413) << chunked.body;
  // Length required and declared-too-large, which the client library would not send.
  const std::string t = daemon_->token("operator");
  EXPECT_EQ(test::status_of(test::raw_exchange(
                daemon_->port(), "POST /api/v1/aircraft HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + t +
                                     "\r\nContent-Type: application/json\r\n\r\n")),
            411);
  EXPECT_EQ(
      test::status_of(test::raw_exchange(
          daemon_->port(), "POST /api/v1/aircraft/" + id + "/import HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + t +
                               "\r\nContent-Type: text/csv\r\nContent-Length: 33554433\r\n\r\n")),
      413);
  expect_healthy();
}

TEST_F(DaemonTest, ARejectedImportLeavesTheStoredCountUnchanged) {
  auto ops = client("operator");
  const auto id = std::to_string(create_gtm(ops));
  const std::string table = test::read_text(test::gtm_dir() / "rb_rudder_right.csv");
  ASSERT_EQ(ops.request("POST", "/api/v1/aircraft/" + id + "/import", table, "text/csv").status, 201);
  const auto before = test::points_stored(ops);
  ASSERT_EQ(before, 4347);
  const std::string broken = table + "complete,10,0,0.1,0,0,-30,0,0,0,0,0\n";  // last row short
  const auto r = ops.request("POST", "/api/v1/aircraft/" + id + "/import", broken, "text/csv");
  expect_problem(r, 400);
  EXPECT_EQ(json_of(r).at("line").as_int64(), 4351);
  EXPECT_EQ(test::points_stored(ops), before);
  const auto datasets = json_of(ops.get("/api/v1/datasets?aircraft=" + id));
  EXPECT_EQ(datasets.at("datasets").as_array().size(), 1u);
}

TEST_F(DaemonTest, RequestsAreLoggedWithIdMethodPathStatusAndDuration) {
  auto c = client("");
  const auto r = c.request("GET", "/api/v1/health", {}, {}, {{"x-request-id", "trace-me-42"}});
  EXPECT_EQ(r.header("x-request-id").value_or(""), "trace-me-42");
  daemon_->signal(SIGTERM);
  ASSERT_EQ(daemon_->wait(), 0);
  const std::string log = test::read_text(data_ / "log" / "rotaryd.log");
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(trace-me-42 GET /api/v1/health 200 [0-9.]+ms)"))) << log;
  EXPECT_NE(log.find("stopped; database closed"), std::string::npos);
}

TEST_F(DaemonTest, ASecondDaemonOnTheSameDataDirectoryRefusesToStart) {
  test::DaemonProcess second(data_);
  EXPECT_EQ(second.run_to_exit(), 1);
  EXPECT_NE(second.output().find("in use by another rotaryd"), std::string::npos) << second.output();
  expect_healthy();
}

TEST_F(DaemonTest, SigtermFinishesTheRequestInFlightThenExitsZero) {
  auto ops = client("operator");
  const auto id = std::to_string(create_gtm(ops));
  const std::string table = test::read_text(test::gtm_dir() / "rb_neutral.csv");
  const std::string head = "POST /api/v1/aircraft/" + id +
                           "/import?config=late HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                           daemon_->token("operator") +
                           "\r\nContent-Type: text/csv\r\nContent-Length: " + std::to_string(table.size()) + "\r\n\r\n";
  std::string answer;
  std::thread sender([&] {
    // Half the body, the signal, then the rest: the request is in flight throughout.
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(daemon_->port());
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    const std::string first = head + table.substr(0, table.size() / 2);
    ASSERT_EQ(::send(fd, first.data(), first.size(), MSG_NOSIGNAL), static_cast<ssize_t>(first.size()));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    daemon_->signal(SIGTERM);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const std::string rest = table.substr(table.size() / 2);
    ::send(fd, rest.data(), rest.size(), MSG_NOSIGNAL);
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) answer.append(buf, static_cast<std::size_t>(n));
    ::close(fd);
  });
  sender.join();
  EXPECT_EQ(test::status_of(answer), 201) << answer;
  EXPECT_NE(answer.find("Connection: close"), std::string::npos) << "the daemon closes after the last answer";
  EXPECT_EQ(daemon_->wait(), 0) << daemon_->output();
  // What was answered 201 is there after a restart.
  daemon_->start();
  auto again = client("engineer");
  const auto ds = json_of(again.get("/api/v1/datasets?aircraft=" + id));
  ASSERT_EQ(ds.at("datasets").as_array().size(), 1u);
  EXPECT_EQ(ds.at("datasets").at(0).at("points").as_int64(), 4347);
}

TEST_F(DaemonTest, ADatabaseNewerThanTheBinaryIsRefusedAtStart) {
  daemon_->signal(SIGTERM);
  ASSERT_EQ(daemon_->wait(), 0);
  {
    store::Connection c((data_ / "rotary.db").string(), store::Connection::Mode::read_write_create);
    c.exec("PRAGMA user_version = 99");
  }
  test::DaemonProcess newer(data_);
  EXPECT_EQ(newer.run_to_exit(), 1);
  EXPECT_NE(newer.output().find("newer than this rotaryd"), std::string::npos) << newer.output();
}

// A client that opens a connection and dribbles a header (or sends nothing) is cut
// off after the header timeout; a kept-alive idle one after the idle timeout.
TEST(DaemonTimeouts, SlowHeadersAndIdleConnectionsAreClosed) {
  test::TempDir dir("rotaryd-timeouts");
  test::DaemonProcess daemon(dir.path() / "var", {"--header-timeout-ms", "300", "--idle-timeout-ms", "600"});
  daemon.start();
  const auto t0 = std::chrono::steady_clock::now();
  const std::string partial =
      test::raw_exchange(daemon.port(), "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n", std::chrono::milliseconds(5000));
  const auto header_wait = std::chrono::steady_clock::now() - t0;
  EXPECT_TRUE(partial.empty()) << partial;
  EXPECT_GE(header_wait, std::chrono::milliseconds(250));
  EXPECT_LT(header_wait, std::chrono::milliseconds(3000)) << "closed by the header timeout, not the client's";

  const auto t1 = std::chrono::steady_clock::now();
  const std::string idle = test::raw_exchange(daemon.port(), "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n",
                                              std::chrono::milliseconds(5000), false);
  const auto idle_wait = std::chrono::steady_clock::now() - t1;
  EXPECT_EQ(test::status_of(idle), 200);
  EXPECT_GE(idle_wait, std::chrono::milliseconds(500));
  EXPECT_LT(idle_wait, std::chrono::milliseconds(3000));
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait(), 0);
}

// HEAD is answered like GET without the body, and the connection stays usable.
TEST_F(DaemonTest, HeadAnswersWithHeadersOnlyAndKeepsTheConnection) {
  const std::string both =
      "HEAD /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\nGET /api/v1/health HTTP/1.1\r\nHost: x\r\nConnection: "
      "close\r\n\r\n";
  const std::string answer = test::raw_exchange(daemon_->port(), both, std::chrono::milliseconds(3000), false);
  const auto second = answer.find("HTTP/1.1 200", 1);
  ASSERT_NE(second, std::string::npos) << answer;
  const std::string head_part = answer.substr(0, second);
  EXPECT_EQ(test::status_of(head_part), 200);
  EXPECT_EQ(head_part.find("\"status\""), std::string::npos) << "a HEAD answer has no body";
  EXPECT_NE(answer.find("\"status\":\"ok\"", second), std::string::npos) << "the GET after it is intact";
}

// The build-up export is streamed (chunked) by the real server; the client gets the
// whole table, footer included, and the same table as HTTP/1.0 (no chunking: the
// body ends with the connection).
TEST_F(DaemonTest, TheBuildUpExportStreamsWholeOverHttp) {
  auto ops = client("operator");
  const auto id = create_gtm(ops);
  const std::string table = test::read_text(test::gtm_dir() / "rb_neutral.csv");
  for (const std::string config : {"B", "BW"}) {
    // The table's own config column names it "complete": rename it per import.
    const std::string renamed =
        std::regex_replace(table, std::regex("^complete,", std::regex::multiline), config + ",");
    const auto r = ops.request("POST", "/api/v1/aircraft/" + std::to_string(id) + "/import", renamed, "text/csv");
    ASSERT_EQ(r.status, 201) << r.body;
  }
  auto eng = client("engineer");
  const std::string target = "/api/v1/aircraft/" + std::to_string(id) + "/buildup?format=csv";
  const auto r = eng.get(target);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.header("transfer-encoding").value_or(""), "chunked");
  // Two rows per condition (B and BW), 4347 conditions, each BW row adding nothing: the same table twice.
  std::size_t rows = 0;
  std::size_t zero_increments = 0;
  std::istringstream in(r.body);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') {
      if (!line.empty()) last = line;
      continue;
    }
    ++rows;
    if (line.find(",W,B,0,0,0,0,0,0,0,0,") != std::string::npos) ++zero_increments;
  }
  EXPECT_EQ(rows, 1u + 2u * 4347u);  // header + rows
  EXPECT_EQ(zero_increments, 4347u);
  EXPECT_EQ(last,
            "# 4347 conditions exported; 0 left out, not measured on every configuration compared at their "
            "control setting");

  // HTTP/1.0 by hand: the same bytes, ended by the close.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(daemon_->port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::string req =
      "GET " + target + " HTTP/1.0\r\nAuthorization: Bearer " + daemon_->token("engineer") + "\r\n\r\n";
  ASSERT_EQ(::write(fd, req.data(), req.size()), static_cast<ssize_t>(req.size()));
  std::string got;
  char buf[65536];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  const auto body_at = got.find("\r\n\r\n");
  ASSERT_NE(body_at, std::string::npos);
  EXPECT_EQ(got.substr(body_at + 4), r.body);
}

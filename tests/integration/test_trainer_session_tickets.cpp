// Trainer sessions (issue 17, docs/TRAINER_SESSIONS.md), their tickets: checked before
// the upgrade, one-time and short-lived; the limit of live sessions; a storm of bad
// upgrades while the daemon keeps answering. The fixture: trainer_session_fixture.hpp.
#include <atomic>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "tests/integration/trainer_session_fixture.hpp"

namespace rotary::test::trainer_sessions {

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

}  // namespace rotary::test::trainer_sessions

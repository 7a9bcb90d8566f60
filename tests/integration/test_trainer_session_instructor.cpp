// Trainer sessions (issue 17, docs/TRAINER_SESSIONS.md) and the instructor's watch,
// freeze and reset; a restart with sessions live; a daemon stopped with sockets open.
// The fixture: trainer_session_fixture.hpp.
#include <atomic>
#include <csignal>
#include <exception>
#include <map>
#include <optional>
#include <string>
#include <thread>

#include "tests/integration/trainer_session_fixture.hpp"

namespace rotary::test::trainer_sessions {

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
  // Frozen from the freeze to the unfreeze, each applied while its request was out,
  // counted in whole frames (the frames stay due at the stepper's ticks): half a
  // frame either way, and 1 ms for the clocks.
  const auto secs = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  const double half_frame_s = 0.5 / 60.0;
  EXPECT_GE(num(session.at("frozen_s")), secs(unfreeze_sent - freeze_answered) - half_frame_s - 1e-3);
  EXPECT_LE(num(session.at("frozen_s")), secs(unfreeze_answered - freeze_sent) + half_frame_s + 1e-3);
  // The watcher hears the end.
  const auto end = read_until(
      watcher, [](const object& m) { return is_type(m, "end"); }, 3s);
  ASSERT_TRUE(end) << "the watcher is told the session ended";
  EXPECT_EQ(end->at("reason"), "closed");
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
// Stopping with sockets open (TrainerSessionStopTest: a daemon of each test's own).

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

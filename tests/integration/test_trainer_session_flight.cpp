// Flying a trainer session (issue 17, docs/TRAINER_SESSIONS.md): state frames at the
// frame rate, control frames applied or answered with an error frame, the end (closed,
// ended, vanished) and the session kept as a simulation whose request flies it again,
// a card item's verdict, who may end a session, a slow client given the newest frames.
// The fixture: trainer_session_fixture.hpp.
#include <boost/json/serialize.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/integration/csv_history.hpp"
#include "tests/integration/trainer_session_fixture.hpp"

namespace rotary::test::trainer_sessions {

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
  // The stepper's own account on /metrics: the frames it sent, at least those read here.
  {
    auto c = http("engineer");
    const auto m = c.get("/metrics");
    ASSERT_EQ(m.status, 200);
    const auto at = m.body.find("\nrotary_trainer_frames_sent ");
    ASSERT_NE(at, std::string::npos) << m.body;
    EXPECT_GE(std::stod(m.body.substr(at + 28)), static_cast<double>(frames.size()));
    EXPECT_NE(m.body.find("\nrotary_trainer_frame_lateness_max_seconds "), std::string::npos);
  }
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

using test::Csv;
using test::parse_csv;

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

}  // namespace rotary::test::trainer_sessions

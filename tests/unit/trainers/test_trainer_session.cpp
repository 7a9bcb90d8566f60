// A real-time trainer session, sans-IO (issue 17's core): frames stepped to the
// caller's clock, the latest controls, bad control frames answered and ignored,
// freeze (the clock stops too), reset to the spin entry, the time limit, the frames
// and the history.
#include <gtest/gtest.h>

#include <cmath>

#include "server/trainers/trainer_session.hpp"
#include "tests/unit/trainers/trainer_test_data.hpp"

namespace rotary::trainer_session_tests {

using analysis::TrainerPhase;
using trainers::SessionEnd;
using trainers::TrainerSession;

trainers::TrainerSessionInputs inputs(double max_duration_s = 1800.0) {
  trainers::TrainerSessionInputs in;
  in.parameters = trainer_test::ta4j_document().parameters;
  in.loading = {true, 3000.0};
  in.start.trim_deg = 4.0;
  in.seed = 9;
  in.max_duration_s = max_duration_s;
  return in;
}

std::string field_of(const std::optional<boost::json::object>& e) {
  if (!e) return "(applied)";
  EXPECT_EQ(e->at("type").as_string(), "error");
  return std::string(e->at("field").as_string());
}

TEST(TrainerSession, StepsWholeFramesToTheCallersClock) {
  TrainerSession s(inputs());
  EXPECT_EQ(s.advance_to(1.0), 60u);  // 60 Hz
  EXPECT_EQ(s.advance_to(1.0), 0u);
  EXPECT_EQ(s.advance_to(1.0 + 0.5 / 60.0), 0u);  // half a frame: not yet
  EXPECT_EQ(s.advance_to(1.5), 30u);
  EXPECT_NEAR(s.state().t_s, 1.5, 1e-9);
}

// The caller ticks at k / frame_hz, rounded to its clock's nanoseconds: every tick of
// a long session steps exactly one frame (the model's t_s sums rounding errors;
// counting frames from t_s left a frame due at a tick unstepped, and the next tick
// stepped two). Also after a freeze that began and ended mid-frame. Flown from
// 60 000 ft at idle until the ground (about 14 minutes) or the 30 minutes.
TEST(TrainerSession, EveryTickOfALongSessionStepsExactlyOneFrame) {
  auto in = inputs();
  in.start.altitude_ft = 60000.0;
  TrainerSession s(in);
  const auto tick_s = [](std::uint64_t k) { return std::floor(static_cast<double>(k) / 60.0 * 1e9) * 1e-9; };
  std::size_t not_one = 0;
  std::size_t ticks = 0;
  for (std::uint64_t k = 1; k <= 108'000 && s.ended() == SessionEnd::none; ++k) {
    if (k > 20'000 && k < 20'600) continue;  // frozen: the caller's clock goes on
    if (k == 20'600) s.set_frozen(false, tick_s(k) - 0.6 / 60.0);
    const auto stepped = s.advance_to(tick_s(k));
    if (s.ended() == SessionEnd::none && stepped != 1) ++not_one;
    ++ticks;
    if (k == 20'000) s.set_frozen(true, tick_s(k) + 0.3 / 60.0);
  }
  EXPECT_EQ(not_one, 0u) << "of " << ticks << " ticks";
  EXPECT_GT(ticks, 45'000u) << "the session was to fly over 12 minutes (it ended: "
                            << trainers::session_end_name(s.ended()) << ")";
}

TEST(TrainerSession, TheLatestControlsWinAndAFrameMayGiveSomeOfThem) {
  TrainerSession s(inputs());
  EXPECT_EQ(field_of(s.on_control(R"({"rudder": 0.5, "stick_lateral": -0.25})")), "(applied)");
  EXPECT_EQ(field_of(s.on_control(R"({"rudder": -1})")), "(applied)");
  EXPECT_EQ(s.controls().rudder, -1.0);
  EXPECT_EQ(s.controls().stick_lateral, -0.25);  // kept from the frame before
  EXPECT_EQ(s.controls().trim_deg, 4.0);         // the start's
}

TEST(TrainerSession, BadControlFramesAreAnsweredNamingTheFieldAndChangeNothing) {
  TrainerSession s(inputs());
  const auto before = s.controls();
  EXPECT_EQ(field_of(s.on_control(R"({"rudder": 1.5})")), "rudder");
  EXPECT_EQ(field_of(s.on_control(R"({"stick_lateral": "left"})")), "stick_lateral");
  EXPECT_EQ(field_of(s.on_control(R"({"trim_deg": 40})")), "trim_deg");
  EXPECT_EQ(field_of(s.on_control(R"({"rudder": 0.2, "bogus": 1})")), "bogus");
  const auto not_json = s.on_control("{\"rudder\": ");
  EXPECT_EQ(field_of(not_json), "");
  EXPECT_NE(std::string(not_json->at("detail").as_string()).find("line 1"), std::string::npos);
  EXPECT_EQ(field_of(s.on_control(std::string(trainers::max_control_frame_bytes + 1, ' '))), "");
  EXPECT_EQ(s.controls().rudder, before.rudder);  // the rudder 0.2 with a bogus member was not applied
  EXPECT_EQ(s.controls().stick_lateral, before.stick_lateral);
}

TEST(TrainerSession, FreezingStopsTheClockAndFramesResumeWhereTheyStopped) {
  TrainerSession s(inputs());
  s.advance_to(2.0);
  const double t = s.state().t_s;
  s.set_frozen(true, 2.0);
  EXPECT_EQ(s.advance_to(7.0), 0u);
  EXPECT_EQ(s.state().t_s, t);
  EXPECT_TRUE(s.state_frame().at("frozen").as_bool());
  s.set_frozen(false, 7.0);
  EXPECT_EQ(s.advance_to(7.5), 30u) << "half a second of frames, not the five frozen seconds as well";
  EXPECT_NEAR(s.state().t_s, 2.5, 1e-9);
}

TEST(TrainerSession, ResetGoesBackToTheSpinEntryWithItsControlsAndTheClockGoesOn) {
  TrainerSession s(inputs());
  EXPECT_FALSE(s.reset_to_entry()) << "no entry yet";
  // The Appendix's entry, roughly: stick full aft, full right rudder at once.
  ASSERT_FALSE(s.on_control(R"({"stick_longitudinal": 1, "rudder": 1})"));
  double now = 0.0;
  while (s.state().phase == TrainerPhase::normal && now < 60.0) s.advance_to(now += 0.5);
  ASSERT_EQ(s.state().phase, TrainerPhase::entry);
  s.advance_to(now += 25.0);
  ASSERT_EQ(s.state().phase, TrainerPhase::developed);
  ASSERT_FALSE(s.on_control(R"({"stick_longitudinal": 0, "rudder": -1, "stick_lateral": 1})"));
  const double before = s.state().t_s;
  ASSERT_TRUE(s.reset_to_entry());
  EXPECT_EQ(s.state().phase, TrainerPhase::entry);
  EXPECT_EQ(s.controls().rudder, 1.0) << "the entry's controls";
  EXPECT_EQ(s.state().t_s, before) << "the clock does not go back";
  EXPECT_NEAR(s.state().t_s - s.state().t0_s, 0.0, 1e-9) << "at the departure (t0 is the departing frame's end)";
  s.advance_to(now += 25.0);
  EXPECT_EQ(s.state().phase, TrainerPhase::developed) << "the same spin again";
  const auto& h = s.history();
  for (std::size_t i = 1; i < h.size(); ++i) ASSERT_GT(h[i][0], h[i - 1][0]) << "row " << i;
}

TEST(TrainerSession, EndsAtItsTimeLimit) {
  TrainerSession s(inputs(5.0));
  s.advance_to(10.0);
  EXPECT_EQ(s.ended(), SessionEnd::timeout);
  EXPECT_NEAR(s.state().t_s, 5.0, 1.0 / 60.0);
  EXPECT_EQ(s.advance_to(20.0), 0u);
}

TEST(TrainerSession, TheStateFrameReadsTheInstrumentsInTheCardsUnits) {
  TrainerSession s(inputs());
  s.advance_to(1.0);
  const auto f = s.state_frame();
  EXPECT_EQ(f.at("type").as_string(), "state");
  EXPECT_EQ(f.at("phase").as_string(), "normal");
  EXPECT_NEAR(f.at("altitude_ft").to_number<double>(), s.state().altitude_m / 0.3048, 1e-6);
  EXPECT_NEAR(f.at("ias_kt").to_number<double>(), 150.0, 5.0) << "a second after Table A1's 150 KIAS start";
  const double heading = f.at("heading_deg").to_number<double>();
  EXPECT_TRUE(heading >= 0.0 && heading < 360.0);
  for (const char* k : {"aoa_units", "vertical_speed_ft_min", "pitch_deg", "bank_deg", "turn_needle", "slip_ball",
                        "load_factor", "turns"}) {
    EXPECT_TRUE(f.at(k).is_number()) << k;
  }
}

TEST(TrainerSession, TheHistoryIsATrainerFlightsAtTwentyHertz) {
  TrainerSession s(inputs());
  s.advance_to(2.0);
  const auto& h = s.history();
  ASSERT_EQ(h.size(), 41u);  // t = 0, then every 0.05 s to 2 s
  EXPECT_TRUE(simulations::is_trainer_history(h));
  EXPECT_NEAR(h.back()[0] - h.front()[0], 2.0, 1e-9);
}

}  // namespace rotary::trainer_session_tests

// 6-DOF simulations through the router: queued, run by the service, measured; the
// history in both formats; a test card; bad requests naming their field.
#include <chrono>
#include <iostream>
#include <thread>

#include <map>
#include <numbers>

#include "analysis/simulation/spin_metrics.hpp"
#include "tests/unit/api/api_fixture.hpp"

using namespace rotary;
using rotary::test::ApiFixture;

namespace {

class SimulationRoutes : public ApiFixture {
 protected:
  std::int64_t aircraft_ = 0;
  std::int64_t import(const char* table) {
    if (aircraft_ == 0) aircraft_ = create_gtm();
    return import_csv(aircraft_, test::read_text(test::gtm_dir() / table));
  }
  std::string on_mode(std::int64_t dataset, double duration_s) {
    return R"({"aircraft_id":)" + std::to_string(aircraft_) + R"(,"initial":{"kind":"mode","dataset_id":)" +
           std::to_string(dataset) + R"(},"duration_s":)" + std::to_string(duration_s) + "}";
  }
};

}  // namespace

// Started on the predicted stable right spin of the pro-spin table with its controls
// held, the GTM keeps spinning right: the turn period stays near the predicted one
// (the 6-DOF oscillates about the mode; 20 % covers the oscillation's bias).
TEST_F(SimulationRoutes, ASpinOnAPredictedModeIsRunMeasuredAndCheckedAgainstACard) {
  const auto dataset = import("rb_prospin_right.csv");
  const auto prediction = json_of(get("/api/v1/datasets/" + std::to_string(dataset) + "/prediction"));
  double period_s = 0.0;
  for (const auto& m : prediction.at("modes").as_array()) {
    if (m.at("direction") == "right" && m.at("stable").as_bool()) period_s = m.at("turn_period_s").as_double();
  }
  ASSERT_GT(period_s, 0.0);

  const auto r = post_json("/api/v1/simulations", on_mode(dataset, 12.0), store::Role::engineer);
  ASSERT_EQ(r.status, 202) << r.body;
  const auto id = json_of(r).at("id").as_int64();
  expect_problem(get("/api/v1/simulations/" + std::to_string(id) + "/history"), 409);  // not run yet
  simulations_.start();
  const auto done = wait_simulation(id);
  ASSERT_EQ(done.at("state").as_string(), "completed") << done;
  EXPECT_EQ(done.at("rows").as_int64(), 241);  // 12 s at 20 Hz, both ends
  const auto& metrics = done.at("metrics");
  EXPECT_NE(metrics.at("kind").as_string(), "none") << metrics;

  const auto csv = get("/api/v1/simulations/" + std::to_string(id) + "/history?format=csv");
  ASSERT_EQ(csv.status, 200);
  EXPECT_TRUE(csv.body.starts_with("t_s,north_m,east_m,altitude_m,velocity_m_s,alpha_deg"));
  EXPECT_EQ(std::count(csv.body.begin(), csv.body.end(), '\n'), 242);
  const auto js = json_of(get("/api/v1/simulations/" + std::to_string(id) + "/history"));
  EXPECT_EQ(js.at("columns").as_array().size(), 22u);
  EXPECT_EQ(js.at("rows").as_array().size(), 241u);

  const std::string card =
      R"({"name":"GTM right spin","items":[{"id":"1","test_item":"developed right spin",)"
      R"("phase":"developed","checks":[{"quantity":"seconds_per_turn","min":)" +
      std::to_string(0.8 * period_s) + R"(,"max":)" + std::to_string(1.2 * period_s) +
      R"(},{"quantity":"alpha_mean_deg","min":20,"max":80}]},)"
      R"({"id":"2","test_item":"recovered","phase":"spin","checks":[{"quantity":"turns_to_recover","max":2}]}]})";
  const auto c = post_json("/api/v1/simulations/" + std::to_string(id) + "/card", card, store::Role::engineer);
  ASSERT_EQ(c.status, 200) << c.body;
  const auto res = json_of(c);
  EXPECT_TRUE(res.at("items").at(0).at("passed").as_bool()) << res;
  // No recovery input was made: the second item fails, and says why.
  EXPECT_FALSE(res.at("items").at(1).at("passed").as_bool());
  EXPECT_EQ(res.at("items").at(1).at("checks").at(0).at("why").as_string(), "the spin did not recover");
  EXPECT_EQ(res.at("checks_failed").as_int64(), 1);
}

TEST_F(SimulationRoutes, BadRequestsNameTheField) {
  const auto recovery = import("rb_recovery_right.csv");
  auto field_of = [&](const std::string& body) {
    const auto r = post_json("/api/v1/simulations", body, store::Role::engineer);
    expect_problem(r, 422);
    return std::string(json_of(r).at("field").as_string());
  };
  const std::string a = R"({"aircraft_id":)" + std::to_string(aircraft_);
  EXPECT_EQ(field_of(R"({"aircraft_id":999,"initial":{"kind":"trim","velocity_m_s":40}})"), "aircraft_id");
  EXPECT_EQ(field_of(a + R"(,"initial":{"kind":"cruise"}})"), "initial.kind");
  // The recovery-right table has no stable right spin (its stable mode is to the left).
  EXPECT_EQ(field_of(a + R"(,"initial":{"kind":"mode","dataset_id":)" + std::to_string(recovery) + "}}"),
            "initial.dataset_id");
  EXPECT_EQ(field_of(a + R"(,"initial":{"kind":"trim","velocity_m_s":40},"controls":[{"t_s":1},{"t_s":1}]})"),
            "controls[1].t_s");
  EXPECT_EQ(field_of(a + R"(,"initial":{"kind":"trim","velocity_m_s":40},"duration_s":3600})"), "duration_s");
  EXPECT_EQ(field_of(a + R"(,"initial":{"kind":"trim","velocity_m_s":40},"stepper":"euler"})"), "stepper");
  // RK4 records whole steps: an output finer than its step is refused; DOPRI5's
  // dense output is not bound to a step, and takes it.
  const std::string fine = R"(,"initial":{"kind":"trim","velocity_m_s":40},"duration_s":0.1,"output_interval_s":0.001)";
  EXPECT_EQ(field_of(a + fine + "}"), "output_interval_s");
  EXPECT_EQ(post_json("/api/v1/simulations", a + fine + R"(,"stepper":"dopri5"})", store::Role::engineer).status, 202);
  EXPECT_EQ(field_of(a + R"(,"initial":{"kind":"trim","velocity_m_s":40},"duration_s":0.1,"output_interval_s":1e-5,)"
                         R"("stepper":"dopri5"})"),
            "output_interval_s");
  EXPECT_EQ(field_of(a + R"(,"initial":{"kind":"trim","velocity_m_s":40},"aero":{"model":"f16"}})"), "aero.model");
  EXPECT_EQ(field_of(a + R"(,"initial":{"kind":"trim","velocity_m_s":40,"gear":"down"}})"), "initial.gear");
  expect_problem(
      post_json("/api/v1/simulations", a + R"(,"initial":{"kind":"trim","velocity_m_s":40}})", store::Role::operator_),
      403);
  expect_problem(get("/api/v1/simulations/999"), 404);
}

// A wings-level glide trim held for 5 s stays a glide: no spin, no turning.
TEST_F(SimulationRoutes, AGlideTrimIsNoSpin) {
  aircraft_ = create_gtm();
  const auto r = post_json("/api/v1/simulations",
                           R"({"aircraft_id":)" + std::to_string(aircraft_) +
                               R"(,"initial":{"kind":"trim","velocity_m_s":40,"altitude_m":1000},"duration_s":5})",
                           store::Role::engineer);
  ASSERT_EQ(r.status, 202) << r.body;
  simulations_.start();
  const auto done = wait_simulation(json_of(r).at("id").as_int64());
  ASSERT_EQ(done.at("state").as_string(), "completed") << done;
  EXPECT_EQ(done.at("metrics").at("kind").as_string(), "none");
  const auto& entry = done.at("metrics").at("phases").at(0);
  EXPECT_NEAR(entry.at("turns").as_double(), 0.0, 1e-3);
  EXPECT_NEAR(entry.at("alpha_deg").at("amplitude").as_double(), 0.0, 0.01);  // a trim: α stays put
}

// The shipped GTM scenario (glide, pro-spin entry, recovery by neutral controls)
// meets the shipped card written from it: what the demo shows, kept true.
TEST_F(SimulationRoutes, TheShippedGtmSpinPassesItsCard) {
  aircraft_ = create_gtm();
  ASSERT_EQ(aircraft_, 1);  // the scenario names aircraft 1
  const std::filesystem::path root(ROTARY_SOURCE_DIR);
  const auto r = post_json("/api/v1/simulations", test::read_text(root / "data/simulations/gtm-t2-spin-right.json"),
                           store::Role::engineer);
  ASSERT_EQ(r.status, 202) << r.body;
  const auto id = json_of(r).at("id").as_int64();
  simulations_.start();
  const auto done = wait_simulation(id);
  ASSERT_EQ(done.at("state").as_string(), "completed") << done;
  const auto c = post_json("/api/v1/simulations/" + std::to_string(id) + "/card",
                           test::read_text(root / "data/cards/gtm-t2-spin-right.json"), store::Role::engineer);
  ASSERT_EQ(c.status, 200) << c.body;
  const auto res = json_of(c);
  EXPECT_TRUE(res.at("passed").as_bool()) << res;
  EXPECT_EQ(res.at("checks_failed").as_int64(), 0);
}

// Issue 5's GTM case: on the stable right mode of the pro-spin table, pro-spin
// controls held, then at 10 s the recovery-right table's controls (δe +20, δr +30)
// or all controls neutral. Either stops the right spin within two turns; with
// recovery controls the motion goes on as a left spin, as the predictor says of the
// recovery-right table (its stable mode is to the left).
TEST_F(SimulationRoutes, TheGtmRightSpinStopsWithRecoveryControls) {
  const auto dataset = import("rb_prospin_right.csv");
  simulations_.start();
  auto run = [&](const std::string& recovery_knot) {
    const std::string body = R"({"aircraft_id":)" + std::to_string(aircraft_) +
                             R"(,"initial":{"kind":"mode","dataset_id":)" + std::to_string(dataset) +
                             R"(},"duration_s":30,"recovery_at_s":10,"controls":[{"t_s":0,"de_deg":-20,"dr_deg":-30},)"
                             R"({"t_s":10,"de_deg":-20,"dr_deg":-30},)" +
                             recovery_knot + "]}";
    const auto r = post_json("/api/v1/simulations", body, store::Role::engineer);
    EXPECT_EQ(r.status, 202) << r.body;
    return json_of(r).at("id").as_int64();
  };
  // The mean turn rate about the vertical over the last 5 s (deg/s, > 0 right).
  auto final_turn_rate = [&](std::int64_t id) {
    const auto h = json_of(get("/api/v1/simulations/" + std::to_string(id) + "/history"));
    std::map<std::string, std::size_t> col;
    const auto& names = h.at("columns").as_array();
    for (std::size_t k = 0; k < names.size(); ++k) col[std::string(names[k].as_string())] = k;
    double sum = 0.0;
    int n = 0;
    for (const auto& row : h.at("rows").as_array()) {
      const auto& r = row.as_array();
      if (r[col["t_s"]].to_number<double>() < 25.0) continue;
      const auto v = [&](const char* c) { return r[col[c]].to_number<double>(); };
      sum += analysis::vertical_turn_rate_rad_s(v("phi_deg") * std::numbers::pi / 180.0,
                                                v("theta_deg") * std::numbers::pi / 180.0, v("p_rad_s"), v("q_rad_s"),
                                                v("r_rad_s"));
      ++n;
    }
    return sum / n * 180.0 / std::numbers::pi;
  };
  const auto recovery_id = run(R"({"t_s":10.5,"de_deg":20,"dr_deg":30})");
  const auto neutral_id = run(R"({"t_s":10.5,"de_deg":0,"dr_deg":0})");
  // Neutral controls: the spin stops inside the data, within two turns.
  const auto neutral = wait_simulation(neutral_id).at("metrics");
  ASSERT_FALSE(neutral.at("turns_to_recover").is_null()) << neutral;
  EXPECT_LT(neutral.at("turns_to_recover").as_double(), 2.0) << neutral;
  // Recovery controls: the right spin's rate collapses within two turns, but the
  // motion leaves the tables then (α below −5°, |β| above 45° from 10.6 s); a
  // recovery read off held table edges is not claimed, only one back inside.
  const auto m = wait_simulation(recovery_id).at("metrics");
  std::map<std::string, double> first_exit;
  for (const auto& x : m.at("envelope").at("excursions").as_array()) {
    const std::string table(x.at("table").as_string());
    if (!first_exit.contains(table)) first_exit[table] = x.at("first_exit_s").to_number<double>();
  }
  for (const char* table : {"static", "rotary"}) {
    ASSERT_TRUE(first_exit.contains(table)) << m;
    EXPECT_GT(first_exit[table], 10.0) << table;
    EXPECT_LT(first_exit[table], 12.0) << table;
  }
  EXPECT_FALSE(m.at("phases").at(0).at("beyond_data").as_bool()) << m;
  if (!m.at("recovered_at_s").is_null()) {
    const double at = m.at("recovered_at_s").to_number<double>();
    const auto h = json_of(get("/api/v1/simulations/" + std::to_string(recovery_id) + "/history"));
    const auto& names = h.at("columns").as_array();
    const auto col = static_cast<std::size_t>(std::find(names.begin(), names.end(), "outside_data") - names.begin());
    for (const auto& row : h.at("rows").as_array()) {
      const double t = row.as_array()[0].to_number<double>();
      if (t < at || t > at + 1.0) continue;
      EXPECT_EQ(row.as_array()[col].to_number<double>(), 0.0) << "outside the data at " << t << " s";
    }
  }
  // With recovery controls it turns left afterwards (a spin: well over 90°/s); with
  // neutral controls it has stopped turning (a dive and pull-out, under 10°/s).
  EXPECT_LT(final_turn_rate(recovery_id), -90.0);
  EXPECT_LT(std::abs(final_turn_rate(neutral_id)), 10.0);
}

// Cancel: a queued simulation leaves the queue (no history), an unknown one is a
// 404, one that has finished a 409 naming its state, and only engineers may.
TEST_F(SimulationRoutes, ACancelTakesAQueuedSimulationOutAndRefusesAFinishedOne) {
  const auto dataset = import("rb_prospin_right.csv");
  const auto r = post_json("/api/v1/simulations", on_mode(dataset, 2.0), store::Role::engineer);
  ASSERT_EQ(r.status, 202) << r.body;
  const auto id = std::to_string(json_of(r).at("id").as_int64());
  expect_problem(post_json("/api/v1/simulations/" + id + "/cancel", "", store::Role::operator_), 403);
  const auto cancelled = post_json("/api/v1/simulations/" + id + "/cancel", "", store::Role::engineer);
  ASSERT_EQ(cancelled.status, 200) << cancelled.body;
  EXPECT_EQ(json_of(cancelled).at("state"), "cancelled");
  EXPECT_EQ(json_of(cancelled).at("rows").as_int64(), 0);
  // Cancelled before it ran: no history to give.
  expect_problem(get("/api/v1/simulations/" + id + "/history"), 409);
  const auto again = post_json("/api/v1/simulations/" + id + "/cancel", "", store::Role::engineer);
  expect_problem(again, 409);
  EXPECT_NE(again.body.find("cancelled"), std::string::npos) << again.body;
  expect_problem(post_json("/api/v1/simulations/999999/cancel", "", store::Role::engineer), 404);
}

// Where the aerodynamic data end (issue 14): the ranges each model declares, the
// distance of a control setting from the tested ones, and a 6-DOF that says when it
// left them — checked on motions whose exit time is known in closed form.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>

#include "analysis/aero/buildup_model.hpp"
#include "analysis/aero/control_interpolation.hpp"
#include "analysis/aero/dataset_aero_model.hpp"
#include "analysis/aircraft/units.hpp"
#include "analysis/simulation/envelope_tracker.hpp"
#include "analysis/simulation/sixdof.hpp"
#include "tests/support/simple_aero.hpp"

using namespace rotary::analysis;

namespace {

using rotary::test::DragOnly;
using rotary::test::ZeroAero;

// No forces or moments, declaring one table over α [−5°, 20°] and β ±10°.
std::shared_ptr<const AeroModel> empty_air() {
  return std::make_shared<const ZeroAero>(std::vector<TableEnvelope>{
      {"test", {{FlowVariable::alpha_deg, -5.0, 20.0}, {FlowVariable::beta_deg, -10.0, 10.0}}, std::nullopt}});
}

// A body pitching at q = 0.5 rad/s about its principal y axis with no aerodynamics,
// so fast (1000 m/s) that gravity only bends its path down by atan(g t / V): its α
// is q t + atan(g t / V) (0.56° of it from gravity at 1 s), which is 20° at
// t = 20° / (q + g / V) = 0.685 s to 3e-6 s.
SimulationInputs pitching_body() {
  SimulationInputs in;
  in.reference = {1.0, 1.0, 1.0, 0.25};
  in.mass_case = {"block", 10.0, 1.0, 1.0, 1.0, 0.0, 0.25, 1000.0};
  in.aero = empty_air();
  in.initial.altitude_m = 5000.0;
  in.initial.velocity_m_s = 1000.0;
  in.initial.q_rad_s = 0.5;
  in.duration_s = 1.0;
  in.output_interval_s = 1.0 / 120.0;
  return in;
}

constexpr double exit_s = 20.0 * std::numbers::pi / 180.0 / (0.5 + standard_gravity_m_s2 / 1000.0);
constexpr double exit_tolerance_s = 1.0 / 120.0;  // the check's resolution: one RK4 step

}  // namespace

TEST(Envelope, ABuildupTermDeclaresItsGridAndAMirroredOneBothSides) {
  BuildupTerm rudder = parse_buildup_term(
      "alpha_deg,beta_deg,dr_deg,dCn\n0,-10,-30,1\n0,-10,0,0\n0,10,-30,1\n0,10,0,0\n40,-10,-30,1\n40,-10,0,0\n"
      "40,10,-30,1\n40,10,0,0\n",
      3, "rudder");
  rudder.mirror_when_positive = FlowVariable::dr_deg;
  const BuildupModel model({std::move(rudder)});
  const auto e = model.envelope();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].table, "rudder");
  ASSERT_EQ(e[0].axes.size(), 3u);
  EXPECT_EQ(e[0].axes[0].lo, 0.0);
  EXPECT_EQ(e[0].axes[0].hi, 40.0);
  EXPECT_EQ(e[0].axes[2].lo, -30.0);  // tabulated to 0, mirrored to +30
  EXPECT_EQ(e[0].axes[2].hi, 30.0);

  const EnvelopeCheck check(e);
  std::vector<AxisExcess> excess;
  FlowState s;
  s.alpha_deg = 40.0;  // on the edge is inside
  s.controls.dr_deg = 25.0;
  EXPECT_EQ(check.outside(s, excess), 0u);
  s.alpha_deg = 41.0;
  s.beta_deg = -12.0;
  EXPECT_EQ(check.outside(s, excess), 1u);
  ASSERT_EQ(excess.size(), 2u);
  EXPECT_EQ(excess[0].axis, 0u);
  EXPECT_EQ(excess[0].value, 41.0);
  EXPECT_EQ(excess[1].axis, 1u);
}

TEST(Envelope, AControlSettingIsAsFarOutsideAsItIsFromTheTestedHull) {
  // Neutral and pro-spin on a line in (δe, δr): between them inside; beyond the
  // pro-spin end by its distance; off the line by the perpendicular distance.
  const ControlInterpolation line({{0, 0, 0}, {-20, 0, -30}});
  EXPECT_NEAR(line.distance_outside_deg({-10, 0, -15}), 0.0, 1e-12);
  EXPECT_NEAR(line.distance_outside_deg({-24, 0, -36}), std::hypot(4.0, 6.0), 1e-9);
  EXPECT_NEAR(line.distance_outside_deg({-10, 5, -15}), 5.0, 1e-9);  // δa was never tested
  // A triangle: its centroid is inside, a point 3° beyond an edge 3° outside.
  const ControlInterpolation plane({{0, 0, 0}, {-20, 0, 0}, {0, 0, -30}});
  EXPECT_NEAR(plane.distance_outside_deg({-5, 0, -5}), 0.0, 1e-12);
  EXPECT_NEAR(plane.distance_outside_deg({3, 0, -10}), 3.0, 1e-9);
}

TEST(Envelope, DatasetsDeclareTheRangeEveryOneTestedAndTheirSettingsHull) {
  const auto grid = [](ControlSetting c, double alpha_hi, const std::string& label) {
    RotaryDataset d{label, c, {}};
    for (const double a : {0.0, alpha_hi}) {
      for (const double b : {-5.0, 5.0}) {
        for (const double w : {0.0, 0.3}) {
          TestPoint p;
          p.alpha_deg = a;
          p.beta_deg = b;
          p.omega_b_2v = w;
          d.points.push_back(p);
        }
      }
    }
    return d;
  };
  const DatasetAeroModel model({{grid({0, 0, 0}, 90.0, "neutral"), grid({-20, 0, -30}, 60.0, "pro-spin")}, {}});
  const auto e = model.envelope();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].table, "rotary datasets");
  EXPECT_EQ(e[0].axes[0].hi, 60.0);  // the weaker of the two grids
  EXPECT_EQ(e[0].axes[2].hi, 0.3);
  ASSERT_TRUE(e[0].control_hull.has_value());
  const EnvelopeCheck check(e);
  std::vector<AxisExcess> excess;
  FlowState s;
  s.alpha_deg = 30.0;
  s.controls = {-10, 0, -15};
  EXPECT_EQ(check.outside(s, excess), 0u);
  s.controls = {-10, 10, -15};
  EXPECT_EQ(check.outside(s, excess), 1u);
  ASSERT_EQ(excess.size(), 1u);
  EXPECT_EQ(excess[0].axis, 3u);  // the hull, after the three axes
  EXPECT_NEAR(excess[0].value, 10.0, 1e-9);
}

TEST(Envelope, TheTrackerCountsTimeOutsideAndTheWorstValue) {
  // α = 10 t deg sampled every 0.1 s over α [0, 50]: outside from the first sample
  // above 50 (5.1 s) to the end (8 s); each sample counts until the next.
  EnvelopeTracker tracker({{"t", {{FlowVariable::alpha_deg, 0.0, 50.0}}, std::nullopt}});
  for (int i = 0; i <= 80; ++i) {
    FlowState s;
    s.alpha_deg = i;
    tracker.observe(s, 0.1 * i);
  }
  const auto sum = tracker.summary();
  ASSERT_TRUE(sum.first_exit_s);
  EXPECT_NEAR(*sum.first_exit_s, 5.1, 1e-12);
  EXPECT_NEAR(sum.outside_s, 2.9, 1e-9);  // 5.1 … 8.0, the last sample counting for nothing
  ASSERT_EQ(sum.excursions.size(), 1u);
  EXPECT_EQ(sum.excursions[0].variable, "alpha_deg");
  EXPECT_EQ(sum.excursions[0].worst, 80.0);
  EXPECT_NEAR(sum.excursions[0].outside_s, 2.9, 1e-9);
}

TEST(Envelope, TheSixDofFlagsEveryRowBeyondTheDataAndSaysWhen) {
  const auto h = simulate(pitching_body());
  EXPECT_EQ(h.stopped, StopReason::duration);
  ASSERT_TRUE(h.envelope.first_exit_s);
  EXPECT_NEAR(*h.envelope.first_exit_s, exit_s, exit_tolerance_s);
  EXPECT_NEAR(h.envelope.outside_s, 1.0 - exit_s, exit_tolerance_s);
  ASSERT_EQ(h.envelope.excursions.size(), 1u);
  const auto& x = h.envelope.excursions[0];
  EXPECT_EQ(x.table, "test");
  EXPECT_EQ(x.variable, "alpha_deg");
  const double alpha_at_end_deg = (0.5 + std::atan2(standard_gravity_m_s2, 1000.0)) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(x.worst, alpha_at_end_deg, 1e-3);
  for (const auto& r : h.rows) EXPECT_EQ(r.outside_tables != 0, r.alpha_deg > 20.0) << "at " << r.t_s << " s";
}

TEST(Envelope, AskedToStopTheSixDofEndsAtTheFirstExitNamingTableAndVariable) {
  auto in = pitching_body();
  in.outside_data = OutsideData::stop;
  const auto h = simulate(in);
  EXPECT_EQ(h.stopped, StopReason::outside_data);
  ASSERT_TRUE(h.stopped_outside);
  EXPECT_EQ(h.stopped_outside->table, "test");
  EXPECT_EQ(h.stopped_outside->variable, "alpha_deg");
  EXPECT_GT(h.stopped_outside->worst, 20.0);
  ASSERT_FALSE(h.rows.empty());
  EXPECT_NEAR(h.rows.back().t_s, exit_s, exit_tolerance_s);
  EXPECT_NE(h.rows.back().outside_tables, 0u);
  for (std::size_t i = 0; i + 1 < h.rows.size(); ++i) EXPECT_EQ(h.rows[i].outside_tables, 0u);
}

TEST(Envelope, AFallStopsAtTheGroundWithTheLastRowOnIt) {
  // Nose first at terminal speed, V_t = √(2mg / ρ S CD): the speed never changes,
  // so the ground comes at 300 m / V_t and the crossing is exact within a step.
  SimulationInputs in;
  in.reference = {1.0, 1.0, 1.0, 0.25};
  in.mass_case = {"dart", 10.0, 1.0, 1.0, 1.0, 0.0, 0.25, 300.0};
  const double cd = 1.0, rho = 1.2;
  in.aero = std::make_shared<const DragOnly>(
      cd, std::vector<TableEnvelope>{{"drag", {{FlowVariable::alpha_deg, -90.0, 90.0}}, std::nullopt}});
  in.fixed_density_kg_m3 = rho;
  const double v_t = std::sqrt(2.0 * 10.0 * standard_gravity_m_s2 / (rho * 1.0 * cd));
  in.initial.altitude_m = 300.0;
  in.initial.velocity_m_s = v_t;
  in.initial.theta_deg = -90.0;
  in.duration_s = 60.0;
  in.ground_altitude_m = 0.0;
  const auto h = simulate(in);
  EXPECT_EQ(h.stopped, StopReason::ground);
  ASSERT_FALSE(h.rows.empty());
  EXPECT_NEAR(h.rows.back().altitude_m, 0.0, 1e-9);
  EXPECT_NEAR(h.rows.back().t_s, 300.0 / v_t, 1e-6);
  for (const auto& r : h.rows) EXPECT_GE(r.altitude_m, -1e-9);
  EXPECT_FALSE(h.envelope.first_exit_s);  // nose first: α 0, inside throughout

  in.initial.altitude_m = -1.0;  // a start below the ground is refused
  EXPECT_THROW(simulate(in), std::invalid_argument);
}

TEST(Envelope, ACancelledRunEndsAtOnceWithWhatItHad) {
  auto in = pitching_body();
  in.duration_s = 600.0;
  std::atomic<bool> cancel{true};
  in.cancel = &cancel;
  const auto h = simulate(in);
  EXPECT_EQ(h.stopped, StopReason::cancelled);
  ASSERT_EQ(h.rows.size(), 1u);
  EXPECT_EQ(h.rows.back().t_s, 0.0);
}

TEST(Envelope, DatasetsThatShareNoRangeLeaveOnlyOneValueInside) {
  const auto grid = [](ControlSetting c, double alpha_lo, double alpha_hi, const std::string& label) {
    RotaryDataset d{label, c, {}};
    for (const double a : {alpha_lo, alpha_hi}) {
      for (const double b : {-5.0, 5.0}) {
        TestPoint p;
        p.alpha_deg = a;
        p.beta_deg = b;
        d.points.push_back(p);
      }
    }
    return d;
  };
  const DatasetAeroModel model({{grid({0, 0, 0}, 0.0, 20.0, "low α"), grid({-20, 0, -30}, 40.0, 60.0, "high α")}, {}});
  const auto e = model.envelope();
  EXPECT_EQ(e[0].axes[0].lo, 40.0);
  EXPECT_EQ(e[0].axes[0].hi, 40.0);
  EXPECT_NO_THROW(EnvelopeCheck{e});  // a simulation on them runs, flagged
}

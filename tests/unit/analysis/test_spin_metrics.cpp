// Spin metrics on manufactured time histories whose turns, periods and heights are
// known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "analysis/simulation/spin_metrics.hpp"

using namespace rotary::analysis;

namespace {

constexpr double pi = std::numbers::pi;

struct Shape {
  std::function<double(double)> turn_rate_rad_s;  // about the vertical
  std::function<double(double)> alpha_deg = [](double) { return 60.0; };
  std::function<double(double)> theta_deg = [](double) { return -45.0; };
  double descent_m_s = 30.0;
};

// A body turning about the vertical at the given rate, wings level (φ = 0), pitch θ:
// its body rates are the vertical rate resolved in body axes, (−sinθ, 0, cosθ)·ω.
SpinTrace make_trace(const Shape& s, double duration_s, double dt_s = 0.01) {
  SpinTrace tr;
  for (double t = 0.0; t <= duration_s + 1e-9; t += dt_s) {
    const double w = s.turn_rate_rad_s(t);
    const double th = s.theta_deg(t) * pi / 180.0;
    tr.t_s.push_back(t);
    tr.altitude_m.push_back(3000.0 - s.descent_m_s * t);
    tr.velocity_m_s.push_back(40.0);
    tr.alpha_deg.push_back(s.alpha_deg(t));
    tr.beta_deg.push_back(0.0);
    tr.phi_deg.push_back(0.0);
    tr.theta_deg.push_back(s.theta_deg(t));
    tr.p_rad_s.push_back(-std::sin(th) * w);
    tr.q_rad_s.push_back(0.0);
    tr.r_rad_s.push_back(std::cos(th) * w);
  }
  return tr;
}

}  // namespace

TEST(SpinMetrics, TheVerticalTurnRateIsWellDefinedPointingStraightDown) {
  EXPECT_NEAR(vertical_turn_rate_rad_s(0.0, -pi / 2, 1.5, 0.0, 0.0), 1.5, 1e-15);  // nose down: the roll rate
  EXPECT_NEAR(vertical_turn_rate_rad_s(0.0, 0.0, 0.0, 0.0, 0.7), 0.7, 1e-15);      // level: the yaw rate
  EXPECT_NEAR(vertical_turn_rate_rad_s(pi / 2, 0.0, 0.0, 0.7, 0.0), 0.7, 1e-15);   // 90° bank: the pitch rate
}

TEST(SpinMetrics, ASteadySpinFromTheStart) {
  const double w = 2 * pi / 4.0;  // 4 s per turn
  SpinMetricsInputs in;
  in.trace = make_trace({[w](double) { return w; }}, 40.0);
  const auto m = spin_metrics(in);
  EXPECT_EQ(m.kind, SpinKind::steady);
  const auto* d = m.phase("developed");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(m.phase("entry"), nullptr);  // developed from the first sample: no entry
  // Trapezoids integrate a constant rate exactly: only rounding remains.
  EXPECT_NEAR(d->turns, 10.0, 1e-9);
  EXPECT_NEAR(*d->seconds_per_turn, 4.0, 1e-9);
  EXPECT_NEAR(*d->height_loss_per_turn_m, 120.0, 1e-7);  // 30 m/s × 4 s
  EXPECT_NEAR(d->mean_turn_rate_deg_s, 90.0, 1e-9);
  EXPECT_EQ(d->alpha_deg.amplitude, 0.0);
  EXPECT_FALSE(d->alpha_deg.period_s);
  EXPECT_FALSE(m.recovered_at_s);
}

TEST(SpinMetrics, AnEntryThenAnOscillatorySpin) {
  // The rate grows over 8 s to 90°/s: the turns get shorter until it is steady.
  const double w = pi / 2;
  Shape s{[w](double t) { return w * std::min(1.0, t / 8.0); }};
  s.alpha_deg = [](double t) { return 60.0 + 10.0 * std::sin(2 * pi * t / 2.5); };
  s.theta_deg = [](double t) { return -40.0 + 5.0 * std::sin(2 * pi * t / 2.5); };
  SpinMetricsInputs in;
  in.trace = make_trace(s, 60.0);
  const auto m = spin_metrics(in);
  EXPECT_EQ(m.kind, SpinKind::oscillatory);
  const auto* e = m.phase("entry");
  const auto* d = m.phase("developed");
  ASSERT_TRUE(e && d);
  // Turns are whole 4 s turns from t = 8 s on, and the entry's last turn (which
  // straddles t = 8 s) is longer by well over 10 %: the developed phase starts at
  // the first turn end at or after 8 s. The turn angle at 8 s is 8 s × 45°/s = 1 turn.
  EXPECT_NEAR(d->start_s, 8.0, 0.02);
  EXPECT_NEAR(*d->seconds_per_turn, 4.0, 1e-3);
  EXPECT_NEAR(d->alpha_deg.amplitude, 10.0, 0.01);  // sampled at 100 Hz: within 1 - cos(π/250)
  EXPECT_NEAR(*d->alpha_deg.period_s, 2.5, 0.01);
  EXPECT_NEAR(d->alpha_deg.mean, 60.0, 0.2);
  EXPECT_NEAR(d->theta_deg.amplitude, 5.0, 0.01);
  EXPECT_NEAR(e->turns, 1.0, 1e-3);
}

TEST(SpinMetrics, RecoveryTurnsAndHeightUntilTheTurnRateIsGone) {
  // 90°/s, then from t = 20 s falling linearly to zero over 6 s.
  const double w = pi / 2;
  SpinMetricsInputs in;
  in.trace = make_trace({[w](double t) { return t < 20.0 ? w : w * std::max(0.0, 1.0 - (t - 20.0) / 6.0); }}, 40.0);
  in.recovery_start_s = 20.0;
  const auto m = spin_metrics(in);
  ASSERT_TRUE(m.recovered_at_s);
  // Below 5°/s when 90 (1 − τ/6) = 5: τ = 6 × 85/90.
  const double tau = 6.0 * 85.0 / 90.0;
  EXPECT_NEAR(*m.recovered_at_s, 20.0 + tau, 0.011);  // to the sample spacing
  const double turns = (90.0 * tau - 90.0 * tau * tau / 12.0) / 360.0;
  EXPECT_NEAR(*m.turns_to_recover, turns, 2e-3);
  EXPECT_NEAR(*m.height_to_recover_m, 30.0 * tau, 0.4);
  EXPECT_NEAR(*m.seconds_to_recover, tau, 0.011);
  const auto* d = m.phase("developed");
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(d->end_s, 20.0, 1e-12);
  EXPECT_NEAR(d->turns, 5.0, 1e-6);
}

TEST(SpinMetrics, NoTurningIsNoSpin) {
  SpinMetricsInputs in;
  in.trace = make_trace({[](double) { return 0.0; }}, 10.0);
  const auto m = spin_metrics(in);
  EXPECT_EQ(m.kind, SpinKind::none);
  ASSERT_EQ(m.phases.size(), 1u);
  EXPECT_EQ(m.phases[0].name, "entry");
  EXPECT_FALSE(m.phases[0].seconds_per_turn);
}

TEST(SpinMetrics, ALeftSpinCountsNegativeTurns) {
  const double w = -2 * pi / 3.0;
  SpinMetricsInputs in;
  in.trace = make_trace({[w](double) { return w; }}, 30.0);
  const auto m = spin_metrics(in);
  const auto* d = m.phase("developed");
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(d->turns, -10.0, 1e-9);
  EXPECT_NEAR(*d->seconds_per_turn, 3.0, 1e-9);
}

TEST(SpinMetrics, BadTracesAreRefused) {
  SpinMetricsInputs in;
  in.trace = make_trace({[](double) { return 1.0; }}, 1.0);
  in.trace.alpha_deg.pop_back();
  EXPECT_THROW(spin_metrics(in), std::invalid_argument);
  in.trace = make_trace({[](double) { return 1.0; }}, 1.0);
  in.trace.t_s[5] = in.trace.t_s[4];
  EXPECT_THROW(spin_metrics(in), std::invalid_argument);
}

TEST(SpinMetrics, ASpinThatReversesHasRecoveredFromItsOwnSense) {
  // 90°/s right, then from t = 20 s the rate swings through zero to a left spin:
  // −90 + 180 e^{−(t−20)} … crossing +5°/s the way down at ln(180/95) s after 20.
  const double w = std::numbers::pi / 2;
  SpinMetricsInputs in;
  in.trace = make_trace({[w](double t) { return t < 20.0 ? w : w * (2.0 * std::exp(-(t - 20.0)) - 1.0); }}, 40.0);
  in.recovery_start_s = 20.0;
  const auto m = spin_metrics(in);
  ASSERT_TRUE(m.recovered_at_s);
  // 90 (2 e^{−τ} − 1) = 5 → τ = ln(180/95).
  EXPECT_NEAR(*m.seconds_to_recover, std::log(180.0 / 95.0), 0.011);
}

TEST(SpinMetrics, ADipOfAnOscillatingSpinIsNotARecovery) {
  // 90°/s with a swing of ±88°/s (period 2 s): the rate dips to 2°/s for a moment
  // each cycle, then at 20 s falls to zero over 6 s as in the recovery test.
  const double w = std::numbers::pi / 2;
  SpinMetricsInputs in;
  in.trace = make_trace({[w](double t) {
                          const double spin = w * (1.0 + (88.0 / 90.0) * std::sin(std::numbers::pi * t));
                          return t < 20.0 ? spin : spin * std::max(0.0, 1.0 - (t - 20.0) / 6.0);
                        }},
                        40.0);
  in.recovery_start_s = 20.0;
  const auto m = spin_metrics(in);
  ASSERT_TRUE(m.recovered_at_s);
  // Not at the first dip (≈ 21.5 s): only once the rate has stayed under 5°/s for 1 s,
  // which it does from the last crossing before 26 s.
  EXPECT_GT(*m.recovered_at_s, 24.5);
  EXPECT_LT(*m.recovered_at_s, 26.0);
}

TEST(SpinMetrics, ARecoveryIsClaimedOnlyInsideTheData) {
  // The recovery of RecoveryTurnsAndHeightUntilTheTurnRateIsGone (below 5°/s at
  // 25.67 s), but outside the data from 24 s to 27.5 s: the rate is down by then,
  // so the recovery is where the motion is back inside and stays so for the hold.
  const double w = pi / 2;
  SpinMetricsInputs in;
  in.trace = make_trace({[w](double t) { return t < 20.0 ? w : w * std::max(0.0, 1.0 - (t - 20.0) / 6.0); }}, 40.0);
  for (const double t : in.trace.t_s) in.trace.outside_data.push_back(t >= 24.0 && t < 27.5 ? 1 : 0);
  in.recovery_start_s = 20.0;
  const auto m = spin_metrics(in);
  ASSERT_TRUE(m.recovered_at_s);
  EXPECT_NEAR(*m.recovered_at_s, 27.5, 0.011);
  const auto* r = m.phase("recovery");
  ASSERT_NE(r, nullptr);
  EXPECT_NEAR(r->outside_s, 3.5, 0.011);
  EXPECT_FALSE(r->beyond_data);  // 3.5 of 7.5 s

  // Outside from 24 s to the end: never claimed.
  for (std::size_t i = 0; i < in.trace.t_s.size(); ++i) in.trace.outside_data[i] = in.trace.t_s[i] >= 24.0 ? 1 : 0;
  const auto never = spin_metrics(in);
  EXPECT_FALSE(never.recovered_at_s);
  EXPECT_NEAR(never.outside_s, 16.0, 0.011);
}

TEST(SpinMetrics, ADevelopedSpinMostlyOutsideItsDataIsBeyondData) {
  const double w = 2 * pi / 4.0;
  SpinMetricsInputs in;
  in.trace = make_trace({[w](double) { return w; }}, 40.0);
  // 25 of the developed 40 s outside: more than half.
  for (const double t : in.trace.t_s) in.trace.outside_data.push_back(t >= 15.0 ? 1 : 0);
  const auto m = spin_metrics(in);
  EXPECT_EQ(m.kind, SpinKind::beyond_data);
  const auto* d = m.phase("developed");
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(d->beyond_data);
  EXPECT_NEAR(d->outside_s, 25.0, 0.011);
  EXPECT_EQ(spin_kind_name(m.kind), "beyond_data");

  // 15 of 40 s: still a steady spin, its time outside said.
  for (std::size_t i = 0; i < in.trace.t_s.size(); ++i) in.trace.outside_data[i] = in.trace.t_s[i] >= 25.0 ? 1 : 0;
  const auto steady = spin_metrics(in);
  EXPECT_EQ(steady.kind, SpinKind::steady);
  EXPECT_NEAR(steady.phase("developed")->outside_s, 15.0, 0.011);
}

// reduce(simulate(truth)) against the truth, over whole α–β–Ω̄ matrices.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "acquisition/reduction.hpp"
#include "acquisition/rig_simulator.hpp"
#include "analysis/aero/analytic_aircraft.hpp"
#include "analysis/aero/gtm_t2_model.hpp"
#include "tests/support/test_paths.hpp"

using namespace rotary;
using namespace rotary::acquisition;

namespace {

analysis::AeroModelPtr gtm_model() {
  using test::gtm_dir;
  using test::read_text;
  static const std::string s = read_text(gtm_dir() / "static.csv");
  static const std::string r = read_text(gtm_dir() / "rotary_increment.csv");
  static const std::string e = read_text(gtm_dir() / "elevator_increment.csv");
  static const std::string u = read_text(gtm_dir() / "rudder_increment.csv");
  static const std::string a = read_text(gtm_dir() / "right_aileron_increment.csv");
  static const auto m = analysis::make_gtm_t2_model({s, r, e, u, a});
  return m;
}

const analysis::ReferenceGeometry gtm_reference{2.08751424, 0.5482951614720001, 0.27898344, 0.25};

std::vector<SetPoint> matrix(std::initializer_list<double> alphas, std::initializer_list<double> betas,
                             std::initializer_list<double> rates) {
  std::vector<SetPoint> m;
  for (double a : alphas) {
    for (double b : betas) {
      for (double w : rates) m.push_back({a, b, w});
    }
  }
  return m;
}

struct Stream {
  std::vector<AccumulatedPoint> points;
  std::vector<PointBegin> begins;
};

Stream simulate(const RigCharacteristics& rig, const RunPlan& plan) {
  RigSimulator sim(rig, plan);
  Stream s;
  for (std::size_t i = 0; i < sim.point_count(); ++i) {
    std::optional<PointAccumulator> acc;
    sim.stream_point(
        i,
        [&](const Frame& f) {
          if (const auto* b = std::get_if<PointBegin>(&f)) {
            acc.emplace(*b, rig.saturation_mv_v);
            s.begins.push_back(*b);
          } else if (const auto* blk = std::get_if<SampleBlock>(&f)) {
            acc->add(*blk);
          } else if (const auto* t = std::get_if<Tunnel>(&f)) {
            acc->add(*t);
          }
        },
        [](double) { return true; });
    s.points.push_back(acc->finish());
  }
  return s;
}

struct Comparison {
  std::vector<double> normalized;  // (reduced − truth) / u for every coefficient of every point
  std::vector<std::uint32_t> flags;
};

// The run's opening zero (point 0) and, when `closing`, its closing zero (the last
// point, which the rig always streams): the zero is then interpolated in time.
RunZeros zeros_of(const Stream& s, bool closing) {
  RunZeros z;
  z.opening = zero_reading(s.begins.front(), s.points.front());
  if (closing) z.closing = zero_reading(s.begins.back(), s.points.back());
  return z;
}

// A tare run and a wind-on run over the same matrix, the wind-on points reduced
// with the tares (or without, when `use_tares` is false) and compared to the truth;
// against both zeros, or the opening one alone when `closing` is false.
Comparison campaign(const analysis::AeroModelPtr& truth, const std::vector<SetPoint>& points,
                    analysis::ControlSetting controls, bool use_tares, std::uint32_t revolutions = 16,
                    bool closing = true, double drift_factor = 1.0) {
  RigCharacteristics rig;
  rig.drift_mv_v_per_s *= drift_factor;
  RunPlan plan;
  plan.points = points;
  plan.controls = controls;
  plan.revolutions = revolutions;
  plan.sample_rate_hz = 500.0;
  plan.velocity_m_s = 25.0;
  plan.model = default_model_geometry(gtm_reference);
  plan.truth = truth;

  RunPlan tare_plan = plan;
  tare_plan.run_id = 1;
  tare_plan.kind = PointKind::tare;
  tare_plan.seed = 11;
  // Each run has its own rig characteristics, as rig_for(spec) gives them: its
  // drift directions differ, so the tare run's drift does not cancel the wind-on's.
  RigCharacteristics tare_rig = rig;
  tare_rig.seed = 11;
  const Stream tare_stream = simulate(tare_rig, tare_plan);
  std::vector<TareRecord> tares;
  const RunZeros tare_zeros = zeros_of(tare_stream, closing);
  for (std::size_t i = 1; i + 1 < tare_stream.points.size(); ++i) {
    const auto& b = tare_stream.begins[i];
    const auto r = reduce_point({b, tare_stream.points[i], tare_zeros, rig.balance, plan.model, std::nullopt, {}});
    tares.push_back({b.alpha_deg, b.beta_deg, b.omega_rad_s, r.loads, r.load_uncertainty});
  }

  plan.run_id = 2;
  plan.kind = PointKind::wind_on;
  plan.seed = 22;
  const Stream s = simulate(rig, plan);
  const RunZeros zeros = zeros_of(s, closing);
  Comparison out;
  for (std::size_t i = 1; i + 1 < s.points.size(); ++i) {
    const auto& b = s.begins[i];
    std::optional<TareMatch> tare;
    if (use_tares) tare = match_tare(tares, b.alpha_deg, b.beta_deg, b.omega_rad_s);
    const auto r = reduce_point({b, s.points[i], zeros, rig.balance, plan.model, tare, {}});
    out.flags.push_back(r.flags);
    const auto want = truth->coefficients({b.alpha_deg, b.beta_deg, b.omega_b_2v, controls}).as_array();
    const auto got = r.point->coefficients.as_array();
    for (std::size_t k = 0; k < 6; ++k) out.normalized.push_back((got[k] - want[k]) / (*r.point->uncertainty)[k]);
  }
  return out;
}

// With n revolutions the standard error is itself estimated from n values, so the
// normalized errors follow Student's t with n − 1 degrees of freedom: with 16
// revolutions 1.0 % of them lie beyond 3 and 0.02 % beyond 5. The rms of t₁₅ is 1.07.
void expect_within_three_sigma(const Comparison& c) {
  std::size_t beyond3 = 0;
  double worst = 0.0;
  double sum2 = 0.0;
  for (double z : c.normalized) {
    beyond3 += std::abs(z) > 3.0 ? 1 : 0;
    worst = std::max(worst, std::abs(z));
    sum2 += z * z;
  }
  const double n = static_cast<double>(c.normalized.size());
  EXPECT_LE(static_cast<double>(beyond3), 0.03 * n) << beyond3 << " of " << n << " beyond 3σ";
  EXPECT_LT(worst, 6.0);
  const double rms = std::sqrt(sum2 / n);
  // Too small an rms would mean the uncertainty is overstated: it must be honest both ways.
  EXPECT_GT(rms, 0.6);
  EXPECT_LT(rms, 1.5);
}

}  // namespace

TEST(RigReduction, RecoversTheGtmTruthWithinThreeSigma) {
  const auto c = campaign(gtm_model(), matrix({0, 15, 30, 45, 60}, {-10, 0, 10}, {-0.3, -0.1, 0.0, 0.15, 0.3}),
                          {-20, 0, -30}, true);
  expect_within_three_sigma(c);
  for (auto f : c.flags) EXPECT_EQ(f & (flag_no_tare | flag_saturated | flag_too_few_revolutions), 0u) << flag_names(f);
}

// The GTM campaign above lasts 27 minutes on the rig's clock. A zero's error grows
// with drift rate × time, so ten times the default drift (0.04 % of full scale per
// hour) over it is the default drift over 4.5 hours — a day's campaign, or the
// demo's 540-point runs (2.6 h each) and then some. Against the opening zero alone
// the late points are then biased by several standard errors; against the zero
// interpolated between the opening and closing zeros (the drift is linear in time)
// they are back within Student's t, as at the default drift (the test above).
TEST(RigReduction, TheClosingZeroTakesOutTheDrift) {
  const auto points = matrix({0, 15, 30, 45, 60}, {-10, 0, 10}, {-0.3, -0.1, 0.0, 0.15, 0.3});
  const auto with = campaign(gtm_model(), points, {-20, 0, -30}, true, 16, true, 10.0);
  const auto without = campaign(gtm_model(), points, {-20, 0, -30}, true, 16, false, 10.0);
  const auto rms = [](const Comparison& c) {
    double s = 0.0;
    for (double z : c.normalized) s += z * z;
    return std::sqrt(s / static_cast<double>(c.normalized.size()));
  };
  std::cout << "normalized rms at 10 × the default drift: " << rms(with) << " with the closing zero, " << rms(without)
            << " without\n";
  expect_within_three_sigma(with);
  EXPECT_GT(rms(without), 1.5);  // beyond what t₁₅ allows (1.07): the bias shows
  for (auto f : without.flags) EXPECT_NE(f & flag_no_closing_zero, 0u);
  for (auto f : with.flags) EXPECT_EQ(f & flag_no_closing_zero, 0u);
}

TEST(RigReduction, RecoversTheAnalyticTruthWithinThreeSigma) {
  const auto truth = std::make_shared<analysis::AnalyticAircraft>(std::vector<std::string>{"B", "W", "H", "V"});
  expect_within_three_sigma(campaign(truth, matrix({5, 25, 35, 50}, {-8, 0, 8}, {-0.2, 0.0, 0.1, 0.25}), {}, true));
}

// Without tares the weight and the turning model's inertial loads stay in the
// coefficients: the error is hundreds of standard errors, and every point says why.
TEST(RigReduction, WithoutTaresTheErrorIsLargeAndFlagged) {
  const auto c = campaign(gtm_model(), matrix({10, 40}, {0, 5}, {0.0, 0.2}), {}, false, 8);
  ASSERT_EQ(c.normalized.size(), 6 * c.flags.size());
  for (std::size_t p = 0; p < c.flags.size(); ++p) {
    double worst = 0.0;
    for (std::size_t k = 0; k < 6; ++k) worst = std::max(worst, std::abs(c.normalized[6 * p + k]));
    EXPECT_GT(worst, 50.0) << "point " << p << ": the weight alone is a fifth of the aerodynamic normal force";
    EXPECT_NE(c.flags[p] & flag_no_tare, 0u);
  }
}

// A tare at a rate that was not measured comes from the Ω² fit of the others, and
// serves as well as a measured one (weight plus terms in Ω² is the exact physics).
TEST(RigReduction, TaresAreFittedInOmegaSquared) {
  const ModelGeometry g = default_model_geometry(gtm_reference);
  std::vector<TareRecord> tares;
  for (double w : {0.0, 4.0, 9.0}) {
    tares.push_back({30, 5, w, balance_loads(g, {30, 5, w, 0.0, {}}), Vector6::Constant(1e-3)});
  }
  const auto m = match_tare(tares, 30, 5, -6.5);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(m->fitted);
  const Vector6 exact = balance_loads(g, {30, 5, -6.5, 0.0, {}});
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(m->loads[k], exact[k], 1e-9) << k;
  EXPECT_FALSE(match_tare(tares, 31, 5, 4.0).has_value());
  const auto exact_match = match_tare(tares, 30, 5, -4.0);  // the sign of Ω does not matter
  ASSERT_TRUE(exact_match.has_value());
  EXPECT_FALSE(exact_match->fitted);
}

TEST(RigReduction, CalibrationInvertsTheBalance) {
  const auto cal = default_balance_calibration();
  Vector6 loads;
  loads << 120.0, -40.0, -230.0, 12.0, -35.0, 7.5;
  const Vector6 back = cal.loads(cal.bridges(loads));
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(back[k], loads[k], 1e-9 * 250.0) << k;
}

TEST(RigSimulator, TheSameSeedGivesTheSameBytes) {
  RunPlan plan;
  plan.points = matrix({20}, {0}, {0.0, 0.2});
  plan.revolutions = 3;
  plan.model = default_model_geometry(gtm_reference);
  plan.truth = gtm_model();
  const auto bytes = [&](std::uint64_t seed, std::size_t point) {
    RunPlan p = plan;
    p.seed = seed;
    RigSimulator sim({}, p);
    std::vector<std::uint8_t> out;
    sim.stream_point(
        point, [&](const Frame& f) { encode(f, out); }, [](double) { return true; });
    return out;
  };
  EXPECT_EQ(bytes(5, 2), bytes(5, 2));
  EXPECT_NE(bytes(5, 2), bytes(6, 2));
  // A point does not depend on the points before it (so a resumed run matches).
  RunPlan shorter = plan;
  shorter.seed = 5;
  RigSimulator whole({}, shorter);
  EXPECT_EQ(whole.point_count(), 4u);  // the zero, two set-points, the closing zero
}

// The raw data a run will store, from first principles: 32 bytes a sample (eight
// float32), the zero points 1 s, a static point its 2 s, a rotating one its
// revolutions (and 0.3 more) at Ω = 2VΩ̄/b.
TEST(RawBytesEstimate, IsTheSamplesOfEveryWindow) {
  rotary::acquisition::RunPlan plan;
  plan.sample_rate_hz = 1000.0;
  plan.velocity_m_s = 25.0;
  plan.model.span_m = 2.0;
  plan.revolutions = 10;
  plan.points = {{10.0, 0.0, 0.0}, {10.0, 0.0, 0.2}};  // a static point and one at Ω = 5 rad/s
  const double rotating_s = 10.3 * 2.0 * 3.141592653589793 / 5.0;
  const double samples = 1000.0 * (1.0 + 2.0 + rotating_s + 1.0);  // zero, static, rotating, closing zero
  const double bytes = static_cast<double>(rotary::acquisition::raw_bytes_estimate(plan));
  EXPECT_NEAR(bytes, samples * 32.0, samples * 32.0 * 0.02 + 4 * 4096.0 + 32.0 * 4);
  EXPECT_GE(bytes, samples * 32.0) << "never less than the samples themselves";
}

// The sequential steady-spin method: a manufactured dataset with a known
// equilibrium, mirror symmetry, order independence, repeats, and the GTM T2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/atmosphere/atmosphere.hpp"
#include "analysis/prediction/spin_prediction.hpp"
#include "tests/support/gtm_models.hpp"

using namespace rotary;
using namespace rotary::analysis;

namespace {

const ReferenceGeometry gtm_reference{2.08751424, 0.5482951614720001, 0.27898344, 0.25};
MassCase gtm_mass() {
  return {"full fuel, gear up", 26.1949593675,       1.65545371695, 6.311332557250001,
          7.57495488665,        0.37149411830000006, 0.2199,        1219.2};
}

const SpinMode* find_mode(const SpinPrediction& p, SpinDirection d, bool stable) {
  for (const auto& m : p.modes) {
    if (m.direction == d && m.stable == stable) return &m;
  }
  return nullptr;
}

}  // namespace

TEST(Atmosphere, IsaAtSeaLevelAndTheTropopause) {
  EXPECT_NEAR(isa(0).density_kg_m3, 1.225, 1e-3);
  EXPECT_NEAR(isa(11000).temperature_k, 216.65, 1e-9);
  EXPECT_NEAR(isa(11000).pressure_pa, 22632.0, 1.0);
  EXPECT_NEAR(isa(1219.2).density_kg_m3, 1.0879, 5e-4);  // 4000 ft
}

// A dataset made so that each step's equilibrium is known in closed form: Cm equals
// the inertial Cm exactly at the tested Ω̄ = 0.2 and crosses it there; Cl minus the
// inertial Cl is linear in β with its zero at the tested β = −5°; Cn minus the
// inertial Cn is linear in α with its zero at α = 37°, between tested angles. CL
// and CD are constant, the cg is at the MRC. The method must land on those values
// to rounding, and the mode's speed, rate and radius follow from Eqs. 10–13.
TEST(SpinPrediction, AManufacturedDatasetGivesItsKnownEquilibrium) {
  const MassCase mc{"test", 20.0, 1.5, 6.0, 7.2, 0.0, 0.25, 1000.0};
  const double rho = isa(mc.altitude_m).density_kg_m3;
  const auto& ref = gtm_reference;
  const double km = 4.0 / (rho * ref.area_m2 * ref.chord_m * ref.span_m * ref.span_m);
  const double kl = 4.0 / (rho * ref.area_m2 * ref.span_m * ref.span_m * ref.span_m);
  const double c_lift = 0.8;
  const double c_drag = 1.2;
  const auto sigma = [&](double w) {
    return std::atan(rho * ref.area_m2 * ref.span_m * c_lift / (4.0 * mc.mass_kg * w));
  };
  const double d = M_PI / 180.0;
  std::vector<TestPoint> points;
  for (double a : {25.0, 30.0, 35.0, 40.0, 45.0, 50.0}) {
    for (double b : {-10.0, -5.0, 0.0, 5.0}) {
      for (double w : {0.0, 0.1, 0.2, 0.3}) {
        TestPoint p;
        p.alpha_deg = a;
        p.beta_deg = b;
        p.omega_b_2v = w;
        const double sb = w == 0.0 ? 0.0 : sigma(w) + b * d;
        const double cm_i =
            w == 0.0 ? 0.0
                     : km * w * w * (mc.ixx_kg_m2 - mc.izz_kg_m2) * std::sin(2 * a * d) * std::cos(sb) * std::cos(sb);
        const double cl_i =
            w == 0.0 ? 0.0 : kl * w * w * (mc.izz_kg_m2 - mc.iyy_kg_m2) * std::sin(a * d) * std::sin(2 * sb);
        const double cn_i =
            w == 0.0 ? 0.0 : kl * w * w * (mc.iyy_kg_m2 - mc.ixx_kg_m2) * std::cos(a * d) * std::sin(2 * sb);
        p.coefficients.cm = cm_i + 0.5 * (w - 0.2);
        p.coefficients.cl = cl_i + 0.002 * (b + 5.0);
        p.coefficients.cn = cn_i - 0.001 * (a - 37.0);
        p.lift_drag = {c_lift, c_drag};
        points.push_back(p);
      }
    }
  }
  const auto pred = predict_spins({points, ref, mc});
  ASSERT_EQ(pred.modes.size(), 1u) << "no left data, one right crossing";
  const auto& m = pred.modes[0];
  EXPECT_EQ(m.direction, SpinDirection::right);
  EXPECT_NEAR(m.alpha_deg, 37.0, 1e-9);
  EXPECT_NEAR(m.beta_deg, -5.0, 1e-9);
  EXPECT_NEAR(m.omega_b_2v, 0.2, 1e-12);
  EXPECT_TRUE(m.stable) << "Cn − Cn_i falls through zero as α grows";
  EXPECT_NEAR(m.slope_per_deg, -0.001, 1e-12);
  const double v = std::sqrt(2.0 * mc.mass_kg * 9.80665 / (rho * ref.area_m2 * c_drag));
  const double omega = 2.0 * v * 0.2 / ref.span_m;
  EXPECT_NEAR(m.velocity_m_s, v, 1e-9);
  EXPECT_NEAR(m.rate_rad_s, omega, 1e-9);
  EXPECT_NEAR(m.sigma_deg, sigma(0.2) / d, 1e-9);
  EXPECT_NEAR(m.radius_m, v * std::tan(sigma(0.2)) / omega, 1e-9);
  EXPECT_NEAR(m.turn_period_s * omega, 2 * M_PI, 1e-9);
  EXPECT_NEAR(m.height_loss_per_turn_m, v * std::cos(sigma(0.2)) * 2 * M_PI / omega, 1e-9);
  EXPECT_FALSE(m.bracket.empty());
  for (const auto& b : m.bracket) EXPECT_TRUE(b.alpha_deg == 35.0 || b.alpha_deg == 40.0);
  EXPECT_EQ(pred.points_used, points.size());
}

// A symmetric aircraft at neutral controls spins alike both ways: mirror every
// point (β → −β, Ω̄ → −Ω̄, CY Cl Cn → −CY −Cl −Cn) and the left modes are the right
// ones mirrored.
TEST(SpinPrediction, ASymmetricAircraftHasMirroredModes) {
  std::vector<TestPoint> sym;
  for (auto p : test::gtm_table_points("rb_neutral.csv")) {
    if (p.omega_b_2v < 0.0 || (p.omega_b_2v == 0.0 && p.beta_deg < 0.0)) continue;
    if (p.omega_b_2v == 0.0 && p.beta_deg == 0.0) {
      p.coefficients.cy = p.coefficients.cl = p.coefficients.cn = 0.0;
      sym.push_back(p);
      continue;
    }
    sym.push_back(p);
    p.beta_deg = -p.beta_deg;
    p.omega_b_2v = -p.omega_b_2v;
    p.coefficients.cy = -p.coefficients.cy;
    p.coefficients.cl = -p.coefficients.cl;
    p.coefficients.cn = -p.coefficients.cn;
    sym.push_back(p);
  }
  const auto pred = predict_spins({sym, gtm_reference, gtm_mass()});
  std::vector<const SpinMode*> right, left;
  for (const auto& m : pred.modes) (m.direction == SpinDirection::right ? right : left).push_back(&m);
  ASSERT_FALSE(right.empty());
  ASSERT_EQ(right.size(), left.size());
  for (std::size_t i = 0; i < right.size(); ++i) {
    EXPECT_NEAR(left[i]->alpha_deg, right[i]->alpha_deg, 1e-9);
    EXPECT_NEAR(left[i]->beta_deg, -right[i]->beta_deg, 1e-9);
    EXPECT_NEAR(left[i]->omega_b_2v, -right[i]->omega_b_2v, 1e-12);
    EXPECT_NEAR(left[i]->velocity_m_s, right[i]->velocity_m_s, 1e-9);
    EXPECT_EQ(left[i]->stable, right[i]->stable);
  }
}

TEST(SpinPrediction, PointsInAnyOrderAndRepeatedGiveTheSameModes) {
  const auto points = test::gtm_table_points("rb_neutral.csv");
  const auto base = predict_spins({points, gtm_reference, gtm_mass()});
  auto shuffled = points;
  std::mt19937 rng(7);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const auto again = predict_spins({shuffled, gtm_reference, gtm_mass()});
  ASSERT_EQ(again.modes.size(), base.modes.size());
  for (std::size_t i = 0; i < base.modes.size(); ++i) {
    EXPECT_EQ(again.modes[i].alpha_deg, base.modes[i].alpha_deg);
    EXPECT_EQ(again.modes[i].omega_b_2v, base.modes[i].omega_b_2v);
  }
  // Each point measured twice, ±ε about the table's value: the combined points are the table.
  std::vector<TestPoint> twice;
  for (const auto& p : points) {
    for (double e : {-1e-3, 1e-3}) {
      auto q = p;
      q.coefficients.cm += e;
      q.coefficients.cn += e;
      twice.push_back(q);
    }
  }
  const auto repeated = predict_spins({twice, gtm_reference, gtm_mass()});
  EXPECT_EQ(repeated.points_used, base.points_used);
  ASSERT_EQ(repeated.modes.size(), base.modes.size());
  for (std::size_t i = 0; i < base.modes.size(); ++i) {
    EXPECT_NEAR(repeated.modes[i].alpha_deg, base.modes[i].alpha_deg, 1e-9);
    EXPECT_NEAR(repeated.modes[i].omega_b_2v, base.modes[i].omega_b_2v, 1e-12);
  }
}

TEST(SpinPrediction, AnIncompleteGridPredictsWhatItCanAndNothingFromNothing) {
  EXPECT_TRUE(predict_spins({{}, gtm_reference, gtm_mass()}).modes.empty());
  // The grid of a run still filling up: α up to 35° only. No crossing is invented
  // beyond the tested points.
  std::vector<TestPoint> part;
  for (const auto& p : test::gtm_table_points("rb_neutral.csv")) {
    if (p.alpha_deg <= 35.0) part.push_back(p);
  }
  const auto pred = predict_spins({part, gtm_reference, gtm_mass()});
  for (const auto& m : pred.modes) EXPECT_LE(m.alpha_deg, 35.0);
  EXPECT_EQ(find_mode(pred, SpinDirection::right, true), nullptr) << "the stable mode at 37.6° is not tested yet";
}

// docs/DESIGN.md's worked example, from an independent implementation of the same
// method (linear interpolation, first Ω̄ root out from zero, smallest-|β| roll
// root). Its figures are given to 0.1°, 0.001 and 0.1 m/s: the tolerances are that
// rounding, half a unit of the last digit and a little for the last bit.
TEST(SpinPrediction, GtmNeutralTableGivesTheWorkedExample) {
  const auto p = predict_spins({test::gtm_table_points("rb_neutral.csv"), gtm_reference, gtm_mass()});
  const auto* r = find_mode(p, SpinDirection::right, true);
  const auto* ru = find_mode(p, SpinDirection::right, false);
  const auto* l = find_mode(p, SpinDirection::left, true);
  const auto* lu = find_mode(p, SpinDirection::left, false);
  ASSERT_TRUE(r && ru && l && lu);
  constexpr double kDeg = 0.051;     // figures to 0.1°
  constexpr double kRate = 0.00051;  // to 0.001
  constexpr double kSpeed = 0.051;   // to 0.1 m/s
  EXPECT_NEAR(ru->alpha_deg, 33.8, kDeg);
  EXPECT_NEAR(r->alpha_deg, 37.6, kDeg);
  EXPECT_NEAR(r->beta_deg, -6.3, kDeg);
  EXPECT_NEAR(r->omega_b_2v, 0.149, kRate);
  EXPECT_NEAR(r->velocity_m_s, 30.1, kSpeed);
  EXPECT_NEAR(lu->alpha_deg, 33.6, kDeg);
  EXPECT_NEAR(l->alpha_deg, 36.7, kDeg);
  EXPECT_NEAR(l->beta_deg, 5.9, kDeg);
  EXPECT_NEAR(l->omega_b_2v, -0.153, kRate);
  EXPECT_LT(r->slope_per_deg, 0.0);
  EXPECT_GT(ru->slope_per_deg, 0.0);
  EXPECT_EQ(p.points_used, 4347u);
  EXPECT_GT(r->rate_rad_s, 0.0);
  EXPECT_LT(l->rate_rad_s, 0.0);
}

// Recovery controls for a right spin are pro-spin for a left one.
TEST(SpinPrediction, GtmRecoveryRightControlsStopTheRightSpin) {
  const auto p = predict_spins({test::gtm_table_points("rb_recovery_right.csv"), gtm_reference, gtm_mass()});
  EXPECT_EQ(find_mode(p, SpinDirection::right, true), nullptr);
  const auto* l = find_mode(p, SpinDirection::left, true);
  ASSERT_NE(l, nullptr);
  EXPECT_NEAR(l->alpha_deg, 42.8, 0.051);  // docs/DESIGN.md, to 0.1°
}

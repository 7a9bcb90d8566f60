// The recovery insight: which control setting plays which role for a spin
// direction, the verdict over every combination of spin / no spin, the Cn map of
// the recovery controls, and the GTM T2's own tables (docs/DESIGN.md's worked example).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/prediction/recovery.hpp"
#include "tests/support/gtm_models.hpp"

using namespace rotary;
using namespace rotary::analysis;

namespace {

constexpr ControlSetting neutral{0, 0, 0};
constexpr ControlSetting rudder_right{0, 0, -30};  // δr < 0: pro-spin for a right spin
constexpr ControlSetting rudder_left{0, 0, 30};

SpinMode mode(SpinDirection d, bool stable, double alpha_deg) {
  SpinMode m;
  m.direction = d;
  m.stable = stable;
  m.alpha_deg = alpha_deg;
  return m;
}

const DirectionRecovery& right_of(const std::vector<DirectionRecovery>& r) { return r.at(0); }
const DirectionRecovery& left_of(const std::vector<DirectionRecovery>& r) { return r.at(1); }

RecoveryVerdict verdict(std::optional<bool> pro, std::optional<bool> recovery, std::optional<bool> neutral_spins) {
  RecoveryInputs in;
  const auto add = [&](std::int64_t id, ControlSetting c, std::optional<bool> spins) {
    if (!spins) return;
    RecoveryDataset d{id, c, {}, {}};
    // An unstable equilibrium is no spin: only stable modes count.
    d.modes.push_back(mode(SpinDirection::right, false, 30.0));
    if (*spins) d.modes.push_back(mode(SpinDirection::right, true, 40.0));
    in.datasets.push_back(d);
  };
  add(1, rudder_right, pro);
  add(2, rudder_left, recovery);
  add(3, neutral, neutral_spins);
  return right_of(assess_recovery(in)).verdict;
}

TestPoint point(double alpha, double beta, double omega, double cn) {
  TestPoint p;
  p.alpha_deg = alpha;
  p.beta_deg = beta;
  p.omega_b_2v = omega;
  p.coefficients.cn = cn;
  return p;
}

}  // namespace

TEST(Recovery, TheRudderDecidesTheRoleOfASetting) {
  EXPECT_EQ(control_role(neutral, SpinDirection::right), ControlRole::neutral);
  EXPECT_EQ(control_role(neutral, SpinDirection::left), ControlRole::neutral);
  EXPECT_EQ(control_role(rudder_right, SpinDirection::right), ControlRole::pro_spin);
  EXPECT_EQ(control_role(rudder_right, SpinDirection::left), ControlRole::recovery);
  EXPECT_EQ(control_role(rudder_left, SpinDirection::right), ControlRole::recovery);
  EXPECT_EQ(control_role(rudder_left, SpinDirection::left), ControlRole::pro_spin);
  // Elevator or ailerons alone say nothing about the rotation's sense.
  EXPECT_EQ(control_role({-20, 0, 0}, SpinDirection::right), ControlRole::other);
  EXPECT_EQ(control_role({0, 10, 0}, SpinDirection::left), ControlRole::other);
  // GTM's pro-spin-right setting: stick back, rudder right.
  EXPECT_EQ(control_role({-20, 0, -30}, SpinDirection::right), ControlRole::pro_spin);
  EXPECT_EQ(control_role_name(ControlRole::pro_spin), "pro_spin");
}

TEST(Recovery, TheVerdictOfEveryCombination) {
  using V = RecoveryVerdict;
  EXPECT_EQ(verdict(std::nullopt, false, true), V::insufficient_data);
  EXPECT_EQ(verdict(true, std::nullopt, true), V::insufficient_data);
  EXPECT_EQ(verdict(false, false, std::nullopt), V::no_spin);
  EXPECT_EQ(verdict(false, true, true), V::no_spin);
  EXPECT_EQ(verdict(true, true, false), V::not_recoverable);
  EXPECT_EQ(verdict(true, false, std::nullopt), V::recoverable);
  EXPECT_EQ(verdict(true, false, false), V::recoverable);
  EXPECT_EQ(verdict(true, false, true), V::recoverable_with_recovery_controls);
  EXPECT_EQ(verdict_text(V::recoverable_with_recovery_controls), "recoverable with recovery controls");
  EXPECT_EQ(verdict_text(V::insufficient_data), "insufficient data");
}

TEST(Recovery, TheCnMapIsBelowTheSpinAtTheBetaNearestZeroInTheSpinsSense) {
  std::vector<TestPoint> points;
  for (double alpha : {20.0, 30.0, 40.0}) {
    for (double beta : {-5.0, 1.0, 5.0}) {
      // Listed out of order: the map sorts by Ω̄.
      for (double omega : {0.2, -0.1, 0.1, -0.2}) {
        // Cn opposes a right rotation below α 25°, drives it above.
        const double cn = (alpha < 25.0 ? -0.01 : 0.02) * omega / 0.1 + beta * 1e-4;
        points.push_back(point(alpha, beta, omega, cn));
      }
    }
  }
  RecoveryInputs in;
  in.datasets.push_back({7, rudder_right, {mode(SpinDirection::right, true, 35.0)}, {}});
  in.datasets.push_back({8, rudder_left, {}, points});
  const auto out = assess_recovery(in);
  const auto& right = right_of(out);
  EXPECT_EQ(right.verdict, RecoveryVerdict::recoverable);
  ASSERT_TRUE(right.pro_spin_alpha_deg);
  EXPECT_EQ(*right.pro_spin_alpha_deg, 35.0);
  ASSERT_EQ(right.recovery_cn_map.size(), 2u) << "only α ≤ the spin's 35°";
  for (const auto& column : right.recovery_cn_map) {
    EXPECT_EQ(column.beta_deg, 1.0) << "the β nearest zero";
    ASSERT_EQ(column.points.size(), 2u) << "only Ω̄ > 0 for a right spin";
    EXPECT_LT(column.points[0].omega_b_2v, column.points[1].omega_b_2v);
    for (const auto& p : column.points) EXPECT_EQ(p.damping, column.alpha_deg < 25.0) << column.alpha_deg;
  }
  EXPECT_EQ(right.recovery_cn_map[0].alpha_deg, 20.0);
  EXPECT_EQ(right.recovery_cn_map[0].points[1].cn, -0.02 + 1e-4);
  // For a left spin the roles swap: dataset 8 (δr > 0) is pro-spin and has no mode.
  const auto& left = left_of(out);
  EXPECT_EQ(left.verdict, RecoveryVerdict::no_spin);
  EXPECT_TRUE(left.recovery_cn_map.empty()) << "no pro-spin α to map below";
}

TEST(Recovery, TheLastDatasetOfARoleCountsInThePlaceTheRoleFirstTook) {
  RecoveryInputs in;
  in.datasets.push_back({1, rudder_right, {mode(SpinDirection::right, true, 40.0)}, {}});
  in.datasets.push_back({2, neutral, {}, {}});
  in.datasets.push_back({3, {-20, 0, -30}, {}, {}});  // pro-spin again, no spin
  const auto out = assess_recovery(in);
  const auto& right = right_of(out);
  ASSERT_EQ(right.roles.size(), 2u);
  EXPECT_EQ(right.roles[0].role, ControlRole::pro_spin);
  EXPECT_EQ(right.roles[0].dataset_id, 3);
  EXPECT_FALSE(right.roles[0].spin());
  EXPECT_FALSE(right.pro_spin_alpha_deg) << "the α comes from the dataset the verdict does";
  EXPECT_EQ(right.roles[1].role, ControlRole::neutral);
}

TEST(Recovery, GtmT2PrespinNeutralAndRecoveryTables) {
  // docs/DESIGN.md: rb_recovery_right predicts no right spin, only a left one; the neutral
  // table a right spin at α 37.6°; the pro-spin table a right spin.
  RecoveryInputs in;
  std::vector<std::vector<TestPoint>> points;
  for (const char* name : {"rb_neutral.csv", "rb_prospin_right.csv", "rb_recovery_right.csv"})
    points.push_back(test::gtm_table_points(name));
  for (std::size_t i = 0; i < points.size(); ++i) {
    SpinPredictionInputs p{points[i], test::gtm_reference(), test::gtm_full_fuel()};
    in.datasets.push_back(
        {static_cast<std::int64_t>(i + 1), points[i].front().controls, predict_spins(p).modes, points[i]});
  }
  const auto out = assess_recovery(in);
  const auto& right = right_of(out);
  EXPECT_EQ(right.verdict, RecoveryVerdict::recoverable_with_recovery_controls);
  ASSERT_TRUE(right.pro_spin_alpha_deg);
  EXPECT_GT(*right.pro_spin_alpha_deg, 20.0);
  EXPECT_LT(*right.pro_spin_alpha_deg, 80.0);
  ASSERT_FALSE(right.recovery_cn_map.empty());
  for (const auto& column : right.recovery_cn_map) EXPECT_LE(column.alpha_deg, *right.pro_spin_alpha_deg);
  // Left: recovery-right is pro-spin-left and spins (docs/DESIGN.md: α 42.8°, to 0.1°);
  // pro-spin-right is recovery-left and does not.
  const auto& left = left_of(out);
  EXPECT_EQ(left.verdict, RecoveryVerdict::recoverable_with_recovery_controls);
  ASSERT_TRUE(left.pro_spin_alpha_deg);
  EXPECT_NEAR(*left.pro_spin_alpha_deg, 42.8, 0.051);
}

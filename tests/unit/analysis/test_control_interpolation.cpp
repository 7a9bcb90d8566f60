// Interpolation between tested control settings: exact at the settings, exact for
// coefficients linear in the controls (the manufactured case), held at the edges.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/aero/control_interpolation.hpp"

using namespace rotary::analysis;

namespace {

// Any function linear in the controls: a piecewise-linear interpolant reproduces it.
double linear_f(const ControlSetting& c) { return 1.5 + 0.02 * c.de_deg - 0.07 * c.da_deg - 0.03 * c.dr_deg; }

double interpolate(const ControlInterpolation& ci, const std::vector<ControlSetting>& s, const ControlSetting& at,
                   double (*f)(const ControlSetting&)) {
  const auto w = ci.weights(at);
  double sum = 0.0, weights = 0.0;
  for (std::size_t i = 0; i < w.count; ++i) {
    EXPECT_GE(w.terms[i].weight, 0.0);
    sum += w.terms[i].weight * f(s[w.terms[i].index]);
    weights += w.terms[i].weight;
  }
  EXPECT_NEAR(weights, 1.0, 1e-14);
  return sum;
}

// The GTM's four rotary-balance settings: neutral, pro-spin right, recovery right
// and rudder alone. The first three lie on one line (δr = 1.5 δe): a plane, with a
// tested setting on an edge of the hull.
const std::vector<ControlSetting> gtm_settings = {{0, 0, 0}, {-20, 0, -30}, {20, 0, 30}, {0, 0, -30}};

}  // namespace

TEST(ControlInterpolation, OneSettingIsUsedForEveryControl) {
  const ControlInterpolation ci({{-20, 0, -30}});
  EXPECT_EQ(ci.dimension(), 0u);
  const auto w = ci.weights({10, 5, 30});
  ASSERT_EQ(w.count, 1u);
  EXPECT_EQ(w.terms[0].index, 0u);
  EXPECT_EQ(w.terms[0].weight, 1.0);
}

TEST(ControlInterpolation, OnALineIsLinearBetweenNeighboursAndHeldBeyond) {
  const std::vector<ControlSetting> s = {{0, 0, 30}, {0, 0, -30}, {0, 0, 0}};
  const ControlInterpolation ci(s);
  EXPECT_EQ(ci.dimension(), 1u);
  EXPECT_NEAR(interpolate(ci, s, {0, 0, -15}, linear_f), linear_f({0, 0, -15}), 1e-13);
  EXPECT_NEAR(interpolate(ci, s, {0, 0, 12}, linear_f), linear_f({0, 0, 12}), 1e-13);
  // Beyond the tested range: the end setting; off the line (δe, δa never varied): held.
  EXPECT_NEAR(interpolate(ci, s, {0, 0, 45}, linear_f), linear_f({0, 0, 30}), 1e-13);
  EXPECT_NEAR(interpolate(ci, s, {-20, 4, -15}, linear_f), linear_f({0, 0, -15}), 1e-13);
  const auto w = ci.weights({0, 0, -30});
  ASSERT_EQ(w.count, 1u);
  EXPECT_EQ(w.terms[0].index, 1u);
}

TEST(ControlInterpolation, ThreeCollinearSettingsInTwoControlsAreALine) {
  const std::vector<ControlSetting> s = {gtm_settings[0], gtm_settings[1], gtm_settings[2]};
  const ControlInterpolation ci(s);
  EXPECT_EQ(ci.dimension(), 1u);
  const auto w = ci.weights({-10, 0, -15});  // half way from neutral to pro-spin
  ASSERT_EQ(w.count, 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(w.terms[i].index == 0 || w.terms[i].index == 1);
    EXPECT_NEAR(w.terms[i].weight, 0.5, 1e-14);
  }
}

TEST(ControlInterpolation, TheGtmSettingsAreTriangulatedAndLinearFunctionsAreExact) {
  const ControlInterpolation ci(gtm_settings);
  EXPECT_EQ(ci.dimension(), 2u);
  // Hull: pro-spin, rudder alone, recovery, with neutral on the pro-spin–recovery
  // edge, so two triangles, none of zero area.
  EXPECT_EQ(ci.triangles().size(), 2u);
  for (std::size_t i = 0; i < gtm_settings.size(); ++i) {
    const auto w = ci.weights(gtm_settings[i]);
    double own = 0.0;
    for (std::size_t k = 0; k < w.count; ++k) own += w.terms[k].index == i ? w.terms[k].weight : 0.0;
    EXPECT_NEAR(own, 1.0, 1e-12) << i;
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    // A random point of the hull triangle (pro-spin, rudder, recovery).
    double a = u(rng), b = u(rng);
    if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
    const ControlSetting p{-20 + a * 20 + b * 40, 0, -30 + a * 0 + b * 60};
    EXPECT_NEAR(interpolate(ci, gtm_settings, p, linear_f), linear_f(p), 1e-12) << p.de_deg << " " << p.dr_deg;
  }
}

TEST(ControlInterpolation, OutsideThePlaneOfSettingsTheNearestEdgeIsHeld) {
  const ControlInterpolation ci(gtm_settings);
  // Beyond the middle of the rudder–recovery edge, along its outward normal.
  const double nx = 60.0 / std::hypot(60.0, 20.0), ny = -20.0 / std::hypot(60.0, 20.0);
  const ControlSetting outside{10 + 5 * nx, 0, 0 + 5 * ny};
  const auto w = ci.weights(outside);
  ASSERT_EQ(w.count, 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(w.terms[i].index == 2 || w.terms[i].index == 3) << w.terms[i].index;
    EXPECT_NEAR(w.terms[i].weight, 0.5, 1e-12);
  }
  // Far beyond the recovery corner: the recovery setting alone. Aileron, never
  // varied, is ignored.
  EXPECT_NEAR(interpolate(ci, gtm_settings, {40, 15, 70}, linear_f), linear_f({20, 0, 30}), 1e-12);
}

TEST(ControlInterpolation, ALatticeIsTriangulatedWithoutOverlaps) {
  std::vector<ControlSetting> s;
  for (double de : {-20.0, 0.0, 20.0}) {
    for (double dr : {-30.0, 0.0, 30.0}) s.push_back({de, 0, dr});
  }
  const ControlInterpolation ci(s);  // cocircular squares: the constructor checks coverage
  EXPECT_EQ(ci.triangles().size(), 8u);
  for (double de = -20; de <= 20; de += 2.5) {
    for (double dr = -30; dr <= 30; dr += 3.75) {
      EXPECT_NEAR(interpolate(ci, s, {de, 0, dr}, linear_f), linear_f({de, 0, dr}), 1e-12) << de << " " << dr;
    }
  }
}

TEST(ControlInterpolation, RefusesWhatItCannotInterpolate) {
  EXPECT_THROW(ControlInterpolation({}), ControlSpaceError);
  EXPECT_THROW(ControlInterpolation({{0, 0, 0}, {-20, 0, -30}, {0, 0, 0.0001}}), ControlSpaceError);
  try {
    ControlInterpolation({{0, 0, 0}, {-20, 0, 0}, {0, 10, 0}, {0, 0, -30}});
    FAIL() << "three independent controls were accepted";
  } catch (const ControlSpaceError& e) {
    EXPECT_NE(std::string(e.what()).find("independently"), std::string::npos) << e.what();
  }
}

// The JSON of a prediction: the curves to six significant digits, the modes exact.
#include <gtest/gtest.h>

#include <cmath>

#include "server/json/json_text.hpp"
#include "server/runs/prediction_json.hpp"

using namespace rotary;

TEST(PredictionJson, CurvesCarrySixSignificantDigitsAndModesFullPrecision) {
  analysis::SpinPrediction p;
  analysis::SpinCurves::Fig3 f;
  f.beta_deg = -2.5;
  // Values across magnitudes and signs, one that is exact in six digits, a zero.
  f.alpha_deg = {0.0, 4.0, 37.6};
  f.omega_b_2v = {0.056319068099999994, -1.234567890123e-5, 0.15};
  p.right.fig3.push_back(f);
  analysis::SpinMode m;
  m.alpha_deg = 37.61234567891234;
  m.omega_b_2v = 0.31415926535897931;
  p.modes.push_back(m);
  const auto v = runs::to_json(p);
  const auto& drawn = v.at("curves").at("right").at("fig3").at(0);
  EXPECT_EQ(drawn.at("beta_deg").as_double(), -2.5);
  const auto& omega = drawn.at("omega_b_2v").as_array();
  ASSERT_EQ(omega.size(), 3u);
  for (std::size_t i = 0; i < omega.size(); ++i) {
    const double want = f.omega_b_2v[i];
    // Rounded to nearest in the sixth digit: at most half a unit of it.
    EXPECT_LE(std::abs(omega[i].as_double() - want), 5e-6 * std::abs(want)) << i;
  }
  EXPECT_EQ(json::to_json_text(drawn.at("omega_b_2v")), "[0.0563191,-1.23457e-05,0.15]");
  EXPECT_EQ(json::to_json_text(drawn.at("alpha_deg")), "[0.0,4.0,37.6]") << "exact values are kept";
  const auto& mode = v.at("modes").at(0);
  EXPECT_EQ(mode.at("alpha_deg").as_double(), m.alpha_deg) << "a mode is not for drawing only";
  EXPECT_EQ(mode.at("omega_b_2v").as_double(), m.omega_b_2v);
}

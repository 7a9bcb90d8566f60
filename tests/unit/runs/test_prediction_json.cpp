// The JSON of a prediction: the curves to six significant digits, the modes exact.
#include <gtest/gtest.h>

#include <boost/json/parse.hpp>

#include <cmath>
#include <utility>
#include <vector>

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

TEST(PredictionJson, AStoredPredictionReadsBackAsThePredictorReturnedIt) {
  analysis::SpinPrediction p;
  analysis::SpinMode m;
  m.direction = analysis::SpinDirection::left;
  m.alpha_deg = 36.71234567891234;
  m.beta_deg = 5.9;
  m.omega_b_2v = -0.1531;
  m.stable = true;
  m.slope_per_deg = -0.0012;
  m.c_lift = 1.1;
  m.c_drag = 0.95;
  m.velocity_m_s = 30.1;
  m.rate_rad_s = -4.4;
  m.rate_rpm = -42.0;
  m.radius_m = 0.5;
  m.sigma_deg = 3.0;
  m.turn_period_s = 1.43;
  m.descent_rate_m_s = 30.0;
  m.height_loss_per_turn_m = 42.9;
  m.bracket = {{35.0, 5.0, -0.15}, {40.0, 5.0, -0.15}};
  p.modes.push_back(m);
  p.left.fig2.push_back({35.0, 0.0, {0.0, -0.1}, {0.01, 0.02}, {0.0, 0.03}});
  p.left.fig3.push_back({0.0, {35.0, 40.0}, {-0.14, -0.16}});
  p.left.fig4.push_back({35.0, {-5.0, 5.0}, {0.001, -0.002}, {0.0, 0.0}});
  p.left.equilibria.push_back({36.7, 5.9, -0.1531, 0.0123456789, 0.0123});
  p.points_used = 4347;
  p.density_kg_m3 = 1.0874;
  p.notes = {"left spin, α 40: 2 roll equilibria"};
  const auto back = runs::prediction_from_json(boost::json::parse(json::to_json_text(runs::to_json(p))));
  ASSERT_EQ(back.modes.size(), 1u);
  const auto& b = back.modes.front();
  EXPECT_EQ(b.direction, m.direction);
  EXPECT_EQ(b.stable, m.stable);
  // Modes are written in full: they come back to the bit.
  for (const auto& [got, want] :
       std::vector<std::pair<double, double>>{{b.alpha_deg, m.alpha_deg},
                                              {b.beta_deg, m.beta_deg},
                                              {b.omega_b_2v, m.omega_b_2v},
                                              {b.slope_per_deg, m.slope_per_deg},
                                              {b.velocity_m_s, m.velocity_m_s},
                                              {b.rate_rpm, m.rate_rpm},
                                              {b.turn_period_s, m.turn_period_s},
                                              {b.height_loss_per_turn_m, m.height_loss_per_turn_m}}) {
    EXPECT_EQ(got, want);
  }
  ASSERT_EQ(b.bracket.size(), 2u);
  EXPECT_EQ(b.bracket[1].alpha_deg, 40.0);
  // Curves to six significant digits.
  ASSERT_EQ(back.left.equilibria.size(), 1u);
  EXPECT_NEAR(back.left.equilibria[0].cn_aero, 0.0123456789, 5e-6 * 0.0123456789);
  EXPECT_EQ(back.left.fig2.at(0).cm_aero, (std::vector<double>{0.01, 0.02}));
  EXPECT_EQ(back.left.fig3.at(0).omega_b_2v, (std::vector<double>{-0.14, -0.16}));
  EXPECT_EQ(back.left.fig4.at(0).beta_deg, (std::vector<double>{-5.0, 5.0}));
  EXPECT_TRUE(back.right.fig2.empty());
  EXPECT_EQ(back.points_used, 4347u);
  EXPECT_EQ(back.density_kg_m3, 1.0874);
  EXPECT_EQ(back.notes, p.notes);
}

TEST(PredictionJson, ADamagedStoredPredictionIsAnErrorNotADefault) {
  const auto good = runs::to_json(analysis::SpinPrediction{});
  for (const char* member : {"modes", "curves", "points_used", "density_kg_m3", "notes"}) {
    auto bad = good;
    bad.erase(member);
    EXPECT_THROW(runs::prediction_from_json(bad), std::invalid_argument) << member;
  }
  EXPECT_THROW(runs::prediction_from_json(boost::json::value(3)), std::invalid_argument);
}

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "analysis/aero/analytic_aircraft.hpp"
#include "analysis/aero/grid_table.hpp"
#include "analysis/aero/gtm_t2_model.hpp"
#include "analysis/aircraft/coefficient_table.hpp"
#include "tests/support/test_paths.hpp"

using namespace rotary::analysis;

namespace {

GridTable plane() {
  // f(x, y) = 1 + 2x + 3y + 4xy on x ∈ {0, 1, 3}, y ∈ {−1, 2}: multilinear
  // interpolation is exact for it on every cell.
  std::vector<double> xs{0, 1, 3};
  std::vector<double> ys{-1, 2};
  std::vector<double> v;
  for (double x : xs) {
    for (double y : ys) {
      v.push_back(1 + 2 * x + 3 * y + 4 * x * y);
      v.push_back(-x);
    }
  }
  return GridTable({xs, ys}, 2, v);
}

double eval(const GridTable& t, double x, double y, std::size_t k = 0) {
  std::array<double, 2> in{x, y};
  std::array<double, 2> out{};
  t.evaluate(in, out);
  return out[k];
}

std::shared_ptr<const BuildupModel> gtm() {
  using rotary::test::gtm_dir;
  using rotary::test::read_text;
  static const std::string s = read_text(gtm_dir() / "static.csv");
  static const std::string r = read_text(gtm_dir() / "rotary_increment.csv");
  static const std::string e = read_text(gtm_dir() / "elevator_increment.csv");
  static const std::string u = read_text(gtm_dir() / "rudder_increment.csv");
  static const std::string a = read_text(gtm_dir() / "right_aileron_increment.csv");
  static const auto model = make_gtm_t2_model({s, r, e, u, a});
  return model;
}

}  // namespace

TEST(GridTable, BilinearFunctionsAreReproducedExactly) {
  const auto t = plane();
  for (double x : {0.0, 0.25, 1.0, 2.2, 3.0}) {
    for (double y : {-1.0, 0.0, 1.7, 2.0}) {
      EXPECT_NEAR(eval(t, x, y), 1 + 2 * x + 3 * y + 4 * x * y, 1e-12) << x << " " << y;
      EXPECT_NEAR(eval(t, x, y, 1), -x, 1e-12);
    }
  }
}

TEST(GridTable, OutsideTheGridTheEdgeValueIsHeld) {
  const auto t = plane();
  EXPECT_DOUBLE_EQ(eval(t, -5, 0.5), eval(t, 0, 0.5));
  EXPECT_DOUBLE_EQ(eval(t, 9, 9), eval(t, 3, 2));
  std::array<double, 2> in{-1, 0};
  EXPECT_FALSE(t.contains(in));
}

TEST(GridTable, CsvMustFillTheGrid) {
  EXPECT_NO_THROW(parse_grid_csv("a,b,v\n0,0,1\n0,1,2\n1,0,3\n1,1,4\n", 2, "t"));
  EXPECT_THROW(parse_grid_csv("a,b,v\n0,0,1\n0,1,2\n1,0,3\n", 2, "t"), GridError);         // a hole
  EXPECT_THROW(parse_grid_csv("a,b,v\n0,0,1\n0,0,2\n1,0,3\n1,1,4\n", 2, "t"), GridError);  // a repeat
  EXPECT_THROW(parse_grid_csv("a,b,v\n0,0,1\n0,x,2\n", 2, "t"), GridError);                // not a number
}

// The build-up model evaluated at the points of the composed tables gives the
// composed tables: same composition, same data, to the 6 digits they are printed with.
TEST(BuildupModel, ReproducesTheFourComposedGtmTables) {
  const auto model = gtm();
  // Each term alone, built once: a term holds its whole table.
  std::vector<std::unique_ptr<const BuildupModel>> singles;
  for (const auto& term : model->terms()) singles.push_back(std::make_unique<const BuildupModel>(std::vector{term}));
  for (const char* name : {"rb_neutral.csv", "rb_prospin_right.csv", "rb_recovery_right.csv", "rb_rudder_right.csv"}) {
    const auto table = parse_coefficient_table(rotary::test::read_text(rotary::test::gtm_dir() / name));
    double worst = 0.0;
    for (const auto& row : table.rows) {
      const auto& p = row.point;
      FlowState f{p.alpha_deg, p.beta_deg, p.omega_b_2v, p.controls};
      const auto got = model->coefficients(f).as_array();
      const auto want = p.coefficients.as_array();
      // Each of the five terms and the total were rounded to 6 significant digits.
      std::array<double, 6> magnitude{};
      for (const auto& single : singles) {
        const auto part = single->coefficients(f).as_array();
        for (std::size_t k = 0; k < 6; ++k) magnitude[k] += std::abs(part[k]);
      }
      for (std::size_t k = 0; k < 6; ++k) {
        const double tol = 5e-6 * (magnitude[k] + std::abs(want[k])) + 1e-9;
        ASSERT_NEAR(got[k], want[k], tol) << name << " line " << row.line << " coefficient " << k;
        worst = std::max(worst, std::abs(got[k] - want[k]));
      }
    }
    EXPECT_LT(worst, 1e-4) << name;
  }
}

// Positive rudder comes from the negative-rudder data by mirror symmetry.
TEST(BuildupModel, PositiveRudderIsTheMirrorImageOfNegative) {
  const BuildupModel rudder({gtm()->terms().at(3)});
  const auto a = rudder.coefficients({40.0, 8.0, 0.2, {0, 0, 25.0}});
  const auto b = rudder.coefficients({40.0, -8.0, -0.2, {0, 0, -25.0}});
  EXPECT_DOUBLE_EQ(a.cx, b.cx);
  EXPECT_DOUBLE_EQ(a.cm, b.cm);
  EXPECT_DOUBLE_EQ(a.cy, -b.cy);
  EXPECT_DOUBLE_EQ(a.cl, -b.cl);
  EXPECT_DOUBLE_EQ(a.cn, -b.cn);
  EXPECT_NE(a.cn, 0.0);
}

TEST(AnalyticAircraft, IsMirrorSymmetric) {
  const AnalyticAircraft ac({"B", "W", "H", "V"});
  for (double alpha : {5.0, 20.0, 35.0, 60.0}) {
    const FlowState f{alpha, 6.0, 0.25, {-10, 5, -20}};
    const FlowState m{alpha, -6.0, -0.25, {-10, -5, 20}};
    const auto a = ac.coefficients(f);
    const auto b = ac.coefficients(m);
    EXPECT_NEAR(a.cx, b.cx, 1e-15);
    EXPECT_NEAR(a.cz, b.cz, 1e-15);
    EXPECT_NEAR(a.cm, b.cm, 1e-15);
    EXPECT_NEAR(a.cy, -b.cy, 1e-15);
    EXPECT_NEAR(a.cl, -b.cl, 1e-15);
    EXPECT_NEAR(a.cn, -b.cn, 1e-15);
  }
}

TEST(AnalyticAircraft, ComponentsAddUp) {
  const FlowState f{30.0, 5.0, 0.2, {-10, 0, -20}};
  const auto all = AnalyticAircraft({"B", "W", "H", "V"}).coefficients(f).as_array();
  std::array<double, 6> sum{};
  for (const char* c : {"B", "W", "H"}) {
    const auto part = AnalyticAircraft({c}).coefficients(f).as_array();
    for (std::size_t k = 0; k < 6; ++k) sum[k] += part[k];
  }
  // V alone has no H to shield it: compare BWHV − BWH instead.
  const auto bwh = AnalyticAircraft({"B", "W", "H"}).coefficients(f).as_array();
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(bwh[k], sum[k], 1e-14);
  EXPECT_NE(all[5], bwh[5]);
  EXPECT_THROW(AnalyticAircraft({"X"}), std::invalid_argument);
}

// In the autorotation band the wing's rolling moment grows with the rotation (it
// propels); below stall it opposes it (damping).
TEST(AnalyticAircraft, AutorotatesInItsBandAndDampsBelowStall) {
  const AnalyticAircraft w({"W"});
  const auto cl_at = [&](double alpha, double omega) { return w.coefficients({alpha, 0.0, omega, {}}).cl; };
  EXPECT_LT(cl_at(5.0, 0.2) - cl_at(5.0, 0.0), 0.0);
  EXPECT_GT(cl_at(32.0, 0.2) - cl_at(32.0, 0.0), 0.0);
}

// The horizontal tail shields the rudder at high α.
TEST(AnalyticAircraft, RudderLosesPowerBehindTheTailAtHighAlpha) {
  const auto rudder_power = [](const std::vector<std::string>& comps, double alpha) {
    const AnalyticAircraft ac(comps);
    return ac.coefficients({alpha, 0.0, 0.0, {0, 0, -20}}).cn - ac.coefficients({alpha, 0.0, 0.0, {}}).cn;
  };
  const double low = rudder_power({"B", "W", "H", "V"}, 10.0);
  const double high = rudder_power({"B", "W", "H", "V"}, 50.0);
  const double high_unshielded = rudder_power({"B", "W", "V"}, 50.0);
  EXPECT_GT(low, 0.0);  // δr < 0 is pro-right-spin: positive Cn
  EXPECT_LT(high, 0.3 * low);
  EXPECT_NEAR(high_unshielded, low, 1e-12);
}

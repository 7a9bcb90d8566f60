// Aerodynamics built from rotary-balance datasets: against a manufactured model
// sampled on a grid (exact where it must be), against GTM's own database (its four
// rb_*.csv tables were composed from it), and flown by the 6-DOF.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "analysis/aero/dataset_aero_model.hpp"
#include "analysis/aero/oscillation_table.hpp"
#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/prediction/spin_prediction.hpp"
#include "analysis/simulation/sixdof.hpp"
#include "analysis/simulation/spin_metrics.hpp"
#include "tests/support/gtm_models.hpp"

using namespace rotary;
using namespace rotary::analysis;

namespace {

// Linear in α, β, Ω̄ and the controls, so the multilinear tables and the linear
// blend between settings must both reproduce it to rounding.
BodyCoefficients manufactured(double a, double b, double w, const ControlSetting& c) {
  return {0.01 * a - 0.002 * c.de_deg, -0.02 * b + 0.003 * c.dr_deg, -0.05 * a + 0.3 * w,
          -0.001 * b + 0.2 * w,        -0.004 * a - 0.01 * c.de_deg, 0.0005 * b - 0.1 * w - 0.002 * c.dr_deg};
}

RotaryDataset sampled(const std::string& label, const ControlSetting& c) {
  RotaryDataset d{label, c, {}};
  for (double a : {0.0, 20.0, 40.0, 60.0}) {
    for (double b : {-10.0, 0.0, 10.0}) {
      for (double w : {-0.2, 0.0, 0.2, 0.4}) {
        TestPoint p;
        p.alpha_deg = a;
        p.beta_deg = b;
        p.omega_b_2v = w;
        p.controls = c;
        p.coefficients = manufactured(a, b, w, c);
        d.points.push_back(p);
      }
    }
  }
  return d;
}

RotaryDataset gtm_dataset(const std::string& file) {
  const auto t = parse_coefficient_table(test::read_text(test::gtm_dir() / file));
  RotaryDataset d{file, t.rows.front().point.controls, {}};
  for (const auto& r : t.rows) d.points.push_back(r.point);
  return d;
}

std::vector<RotaryDataset> gtm_datasets() {
  return {gtm_dataset("rb_neutral.csv"), gtm_dataset("rb_prospin_right.csv"), gtm_dataset("rb_recovery_right.csv"),
          gtm_dataset("rb_rudder_right.csv")};
}

std::vector<BuildupTerm> gtm_oscillation_terms() {
  std::vector<BuildupTerm> out;
  for (const char* f : {"osc_roll_rate_increment.csv", "osc_pitch_rate_increment.csv", "osc_yaw_rate_increment.csv"}) {
    out.push_back(without_zero_rate_offset(parse_oscillation_table(test::read_text(test::gtm_dir() / f), f).term));
  }
  return out;
}

void expect_coefficients_near(const BodyCoefficients& x, const BodyCoefficients& y, double tol, const std::string& at) {
  const auto a = x.as_array();
  const auto b = y.as_array();
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], tol) << at << " coefficient " << k;
}

}  // namespace

TEST(DatasetAeroModel, ReproducesAManufacturedLinearModelBetweenPointsAndSettings) {
  // A plane of settings (δe, δr), with a tested setting on the hull's edge, as GTM's.
  const DatasetAeroModel model({{sampled("neutral", {0, 0, 0}), sampled("pro-spin", {-20, 0, -30}),
                                 sampled("recovery", {20, 0, 30}), sampled("rudder", {0, 0, -30})},
                                {}});
  for (double a : {3.0, 27.5, 44.0}) {
    for (double b : {-7.5, 2.0}) {
      for (double w : {-0.15, 0.07, 0.33}) {
        for (const ControlSetting c :
             {ControlSetting{-5, 0, -20}, ControlSetting{8, 0, 3}, ControlSetting{0, 0, -30}}) {
          FlowState f;
          f.alpha_deg = a;
          f.beta_deg = b;
          f.omega_b_2v = w;
          f.controls = c;
          expect_coefficients_near(model.coefficients(f), manufactured(a, b, w, c), 1e-12,
                                   "α " + std::to_string(a) + " δe " + std::to_string(c.de_deg));
        }
      }
    }
  }
  // Beyond the tested α (60°) and Ω̄ (0.4): held at the edge, not extrapolated.
  FlowState f;
  f.alpha_deg = 75.0;
  f.omega_b_2v = 0.9;
  expect_coefficients_near(model.coefficients(f), manufactured(60.0, 0.0, 0.4, {}), 1e-12, "beyond the grid");
}

TEST(DatasetAeroModel, AveragesRepeatsAndNamesAMissingPoint) {
  RotaryDataset d = sampled("dataset 7", {0, 0, 0});
  TestPoint repeat = d.points[5];
  repeat.alpha_deg += 0.003;  // the same condition to 0.01°
  repeat.coefficients.cm += 0.02;
  d.points.push_back(repeat);
  const GridTable g = rotary_grid_of(d);
  std::array<double, coefficient_count> out{};
  const std::array<double, 3> x{d.points[5].alpha_deg, d.points[5].beta_deg, d.points[5].omega_b_2v};
  g.evaluate(x, out);
  EXPECT_NEAR(out[4], d.points[5].coefficients.cm + 0.01, 1e-14);

  d.points.erase(d.points.begin() + 13);  // α 20°, β −10°, Ω̄ 0.0
  try {
    (void)rotary_grid_of(d);
    FAIL() << "an incomplete grid was accepted";
  } catch (const DatasetModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dataset 7 has no point at α 20°, β -10°, Ω̄ 0"), std::string::npos) << m;
  }
  EXPECT_THROW(DatasetAeroModel({{sampled("a", {0, 0, 0}), sampled("b", {0, 0, 0})}, {}}), DatasetModelError);
  EXPECT_THROW(DatasetAeroModel({{}, {}}), DatasetModelError);
}

// rb_*.csv are GTM's database evaluated on a grid and printed to 6 significant
// digits: at those grid points the dataset-built model and the database agree to
// the printing. Between the pro-spin and neutral settings the blend is linear.
TEST(DatasetAeroModel, GtmDatasetsAgreeWithTheDatabaseTheyWereComposedFrom) {
  const DatasetAeroModel model({gtm_datasets(), {}});
  const auto database = test::gtm_predictor_model();
  EXPECT_EQ(model.controls().dimension(), 2u);
  for (const auto& d : gtm_datasets()) {
    for (std::size_t i = 0; i < d.points.size(); i += 97) {
      const auto& p = d.points[i];
      FlowState f;
      f.alpha_deg = p.alpha_deg;
      f.beta_deg = p.beta_deg;
      f.omega_b_2v = p.omega_b_2v;
      f.controls = p.controls;
      const auto x = model.coefficients(f).as_array();
      const auto y = database->coefficients(f).as_array();
      for (std::size_t k = 0; k < x.size(); ++k) {
        EXPECT_NEAR(x[k], y[k], 1e-5 * std::max(1.0, std::abs(y[k]))) << d.label << " line " << i << " " << k;
      }
    }
  }
  FlowState f;
  f.alpha_deg = 40.0;
  f.beta_deg = -5.0;
  f.omega_b_2v = 0.15;
  const auto neutral = model.coefficients(f).as_array();
  f.controls = {-20, 0, -30};
  const auto prospin = model.coefficients(f).as_array();
  f.controls = {-5, 0, -7.5};  // a quarter of the way
  const auto quarter = model.coefficients(f).as_array();
  for (std::size_t k = 0; k < quarter.size(); ++k)
    EXPECT_NEAR(quarter[k], 0.75 * neutral[k] + 0.25 * prospin[k], 1e-13);
}

// The same spin flown on the GTM database and on the model built from its four
// rotary-balance tables (same forced-oscillation terms). The two agree at the
// tables' grid points only, and an oscillatory spin amplifies small differences,
// so what must agree is what the spin is, not its trace: direction and kind, and
// α, Ω̄ and the turn period over the developed phase to within a fraction of the
// oscillation itself.
TEST(DatasetAeroModel, FliesTheGtmSpinAsTheDatabaseDoes) {
  SpinPredictionInputs pin{gtm_dataset("rb_prospin_right.csv").points, test::gtm_reference(), test::gtm_full_fuel()};
  const SpinPrediction pred = predict_spins(pin);
  const auto mode = std::find_if(pred.modes.begin(), pred.modes.end(),
                                 [](const SpinMode& m) { return m.direction == SpinDirection::right && m.stable; });
  ASSERT_NE(mode, pred.modes.end());
  const auto fly = [&](AeroModelPtr aero) {
    SimulationInputs in;
    in.reference = test::gtm_reference();
    in.mass_case = test::gtm_full_fuel();
    in.aero = std::move(aero);
    in.initial = initial_state_on_mode(*mode, in.reference, in.mass_case.altitude_m);
    in.controls = ControlSchedule::held({-20.0, 0.0, -30.0});
    in.duration_s = 30.0;
    in.output_interval_s = 0.05;
    const TimeHistory h = simulate(in);
    SpinMetricsInputs m;
    for (const auto& r : h.rows) {
      m.trace.t_s.push_back(r.t_s);
      m.trace.altitude_m.push_back(r.altitude_m);
      m.trace.velocity_m_s.push_back(r.velocity_m_s);
      m.trace.alpha_deg.push_back(r.alpha_deg);
      m.trace.beta_deg.push_back(r.beta_deg);
      m.trace.phi_deg.push_back(r.phi_deg);
      m.trace.theta_deg.push_back(r.theta_deg);
      m.trace.p_rad_s.push_back(r.p_rad_s);
      m.trace.q_rad_s.push_back(r.q_rad_s);
      m.trace.r_rad_s.push_back(r.r_rad_s);
    }
    return spin_metrics(m);
  };
  const SpinMetrics database = fly(test::gtm_simulation_model());
  const SpinMetrics datasets =
      fly(std::make_shared<const DatasetAeroModel>(DatasetAeroInputs{gtm_datasets(), gtm_oscillation_terms()}));
  const PhaseMetrics* db = database.phase("developed");
  const PhaseMetrics* ds = datasets.phase("developed");
  ASSERT_TRUE(db != nullptr && ds != nullptr);
  EXPECT_EQ(datasets.kind, database.kind);
  EXPECT_GT(db->turns, 0.0);  // right
  EXPECT_GT(ds->turns, 0.0);
  const auto& a = db->alpha_deg;
  const auto& b = ds->alpha_deg;
  EXPECT_NEAR(b.mean, a.mean, 0.25 * (a.max - a.min));
  ASSERT_TRUE(db->seconds_per_turn && ds->seconds_per_turn);
  EXPECT_NEAR(*ds->seconds_per_turn, *db->seconds_per_turn, 0.1 * *db->seconds_per_turn);
  std::cout << "developed spin, database vs datasets: alpha mean " << a.mean << " vs " << b.mean << " (range " << a.min
            << ".." << a.max << "), s/turn " << *db->seconds_per_turn << " vs " << *ds->seconds_per_turn << "\n";
}

TEST(OscillationTable, ReadsGtmsTablesAndNamesWhatIsWrongByLineAndColumn) {
  const auto pitch =
      parse_oscillation_table(test::read_text(test::gtm_dir() / "osc_pitch_rate_increment.csv"), "pitch");
  EXPECT_EQ(pitch.rate, FlowVariable::q_hat);
  EXPECT_EQ(pitch.term.outputs, (std::vector<Coefficient>{Coefficient::cx, Coefficient::cz, Coefficient::cm}));
  // Zero-rate offsets removed: nothing at q̂ = 0, the tabulated difference elsewhere.
  const BuildupTerm clean = without_zero_rate_offset(pitch.term);
  std::array<double, 3> at_zero{}, raw{}, raw_zero{}, cleaned{};
  clean.table.evaluate(std::array<double, 2>{40.0, 0.0}, at_zero);
  for (const double v : at_zero) EXPECT_EQ(v, 0.0);
  pitch.term.table.evaluate(std::array<double, 2>{40.0, 0.005}, raw);
  pitch.term.table.evaluate(std::array<double, 2>{40.0, 0.0}, raw_zero);
  clean.table.evaluate(std::array<double, 2>{40.0, 0.005}, cleaned);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(cleaned[k], raw[k] - raw_zero[k], 1e-15);

  const auto fault = [](const std::string& csv) -> std::tuple<int, int, std::string> {
    try {
      (void)parse_oscillation_table(csv, "t");
    } catch (const GridError& e) {
      return {e.line(), e.column(), e.what()};
    }
    return {-1, -1, ""};
  };
  const std::string good_rows = "0,-0.01,0.1\n0,0.01,0.2\n10,-0.01,0.3\n10,0.01,0.4\n";
  EXPECT_EQ(std::get<1>(fault("beta_deg,q_hat,dCm\n" + good_rows)), 1);
  EXPECT_EQ(std::get<1>(fault("alpha_deg,x_hat,dCm\n" + good_rows)), 2);
  EXPECT_EQ(std::get<1>(fault("alpha_deg,q_hat,Cm\n" + good_rows)), 3);
  const auto [line, column, message] = fault("alpha_deg,q_hat,dCm\n0,-0.01,0.1\n0,0.01,abc\n");
  EXPECT_EQ(line, 3);
  EXPECT_EQ(column, 3);
  EXPECT_NE(message.find("not a finite number"), std::string::npos) << message;
  EXPECT_NE(std::get<2>(fault("alpha_deg,q_hat,dCm\n0,0.01,0.1\n0,0.02,0.2\n")).find("include it"), std::string::npos);
  EXPECT_EQ(std::get<0>(fault("alpha_deg,q_hat,dCm\n" + good_rows)), -1);
}

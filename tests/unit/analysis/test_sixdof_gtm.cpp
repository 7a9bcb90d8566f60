// The GTM T2 flown by the 6-DOF: the simulation model's forced-oscillation terms,
// and a 30 s developed spin started on the mode the steady-spin predictor finds for
// pro-spin controls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/atmosphere/atmosphere.hpp"
#include "analysis/prediction/spin_prediction.hpp"
#include "analysis/simulation/glide_trim.hpp"
#include "analysis/simulation/sixdof.hpp"
#include "tests/support/gtm_models.hpp"

using namespace rotary;
using namespace rotary::analysis;

namespace {

struct Stats {
  double mean = 0.0, min = 1e300, max = -1e300;
  void add(double x, std::size_t n) {
    mean += x / static_cast<double>(n);
    min = std::min(min, x);
    max = std::max(max, x);
  }
};

}  // namespace

// With zero oscillatory rates the simulation model is the predictor's model (the
// tables' zero-rate offsets removed); the rates add only the forced-oscillation
// increments (pitch damping: dCm < 0 for q̂ > 0).
TEST(GtmSimulationModel, AddsOnlyTheForcedOscillationIncrements) {
  const auto model = test::gtm_simulation_model();
  const auto predictor = test::gtm_predictor_model();
  for (double a : {6.0, 37.0, 45.0, 72.0}) {
    for (double w : {0.0, 0.12, -0.3}) {
      FlowState f;
      f.alpha_deg = a;
      f.beta_deg = 4.0;
      f.omega_b_2v = w;
      f.controls = {-20.0, 5.0, -30.0};
      const auto x = model->coefficients(f).as_array();
      const auto y = predictor->coefficients(f).as_array();
      for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(x[k], y[k], 1e-15) << a << " " << w << " " << k;
    }
  }
  FlowState s;
  s.alpha_deg = 40.0;
  s.beta_deg = -5.0;
  s.omega_b_2v = 0.15;
  s.controls = {-20.0, 0.0, -30.0};
  ASSERT_EQ(model->terms().size(), 8u);
  const auto steady = model->coefficients(s);
  s.q_hat = 0.005;
  const auto pitching = model->coefficients(s);
  EXPECT_LT(pitching.cm, steady.cm);
  EXPECT_DOUBLE_EQ(pitching.cl, steady.cl);  // the pitch table has no lateral outputs
  s.q_hat = 0.0;
  s.r_hat = 0.02;
  EXPECT_NE(model->coefficients(s).cn, steady.cn);
}

// Pro-spin controls held (δe −20°, δa 0, δr −30°), full fuel at 1219.2 m, started on
// the predicted stable right mode of rb_prospin_right.csv. The 6-DOF uses the
// component tables (rb_prospin_right.csv was composed from them) plus dynamic
// derivatives and the full tensor with Ixz, which the steady method leaves out, so
// it need not sit exactly on the mode; what must hold is that it stays a developed
// right spin at a spin's angle of attack.
TEST(SixDofGtm, ProSpinControlsKeepTheAircraftInTheDevelopedRightSpin) {
  SpinPredictionInputs pin{test::gtm_table_points("rb_prospin_right.csv"), test::gtm_reference(),
                           test::gtm_full_fuel()};
  const SpinPrediction pred = predict_spins(pin);
  const auto mode = std::find_if(pred.modes.begin(), pred.modes.end(),
                                 [](const SpinMode& m) { return m.direction == SpinDirection::right && m.stable; });
  ASSERT_NE(mode, pred.modes.end());

  SimulationInputs in;
  in.reference = test::gtm_reference();
  in.mass_case = test::gtm_full_fuel();
  in.aero = test::gtm_simulation_model();
  in.initial = initial_state_on_mode(*mode, in.reference, in.mass_case.altitude_m);
  in.controls = ControlSchedule::held({-20.0, 0.0, -30.0});
  in.duration_s = 30.0;
  in.output_interval_s = 0.05;
  const TimeHistory h = simulate(in);
  ASSERT_EQ(h.rows.size(), 601u);
  const auto& end = h.rows.back();
  EXPECT_GT(end.omega_b_2v, 0.05);
  EXPECT_GT(end.alpha_deg, 20.0);
  EXPECT_LT(end.alpha_deg, 80.0);

  std::vector<const TimeHistoryRow*> last;
  for (const auto& r : h.rows) {
    if (r.t_s >= in.duration_s - 5.0 - 1e-9) last.push_back(&r);
  }
  Stats alpha, beta, v, w;
  for (const auto* r : last) {
    alpha.add(r->alpha_deg, last.size());
    beta.add(r->beta_deg, last.size());
    v.add(r->velocity_m_s, last.size());
    w.add(r->omega_b_2v, last.size());
  }
  // Turns from the unwrapped heading, as Table A2 counts them (seed 001).
  double turned_deg = 0.0;
  for (std::size_t i = 1; i < last.size(); ++i) {
    turned_deg += std::remainder(last[i]->psi_deg - last[i - 1]->psi_deg, 360.0);
  }
  const double turns = turned_deg / 360.0;
  const double window_s = last.back()->t_s - last.front()->t_s;
  const double height_lost_m = last.front()->altitude_m - last.back()->altitude_m;
  EXPECT_GT(turns, 1.0);  // a right spin turns clockwise seen from above: ψ grows
  std::ostringstream out;
  out << "predicted mode: alpha " << mode->alpha_deg << " beta " << mode->beta_deg << " V " << mode->velocity_m_s
      << " omega_b_2v " << mode->omega_b_2v << "\n6-DOF last 5 s (mean [min, max]): alpha " << alpha.mean << " ["
      << alpha.min << ", " << alpha.max << "], beta " << beta.mean << " [" << beta.min << ", " << beta.max << "], V "
      << v.mean << " [" << v.min << ", " << v.max << "], omega_b_2v " << w.mean << " [" << w.min << ", " << w.max
      << "]; " << window_s / turns << " s/turn (mode " << mode->turn_period_s << "), " << height_lost_m / turns
      << " m/turn (mode " << mode->height_loss_per_turn_m << ")\n";
  std::cout << out.str();
  RecordProperty("alpha_mean_deg", std::to_string(alpha.mean));
  RecordProperty("beta_mean_deg", std::to_string(beta.mean));
  RecordProperty("velocity_mean_m_s", std::to_string(v.mean));
  RecordProperty("omega_b_2v_mean", std::to_string(w.mean));
}

// The glide trim is an equilibrium of the 6-DOF: flown from it at a fixed density
// (so that nothing changes with height) the state must not move beyond what the
// trim's 1e-10 residuals can start. At 40 m/s the GTM is well above its ~26 m/s stall.
TEST(SixDofGtm, AGlideTrimIsAnEquilibriumOfTheSixDof) {
  GlideTrimInputs t;
  t.reference = test::gtm_reference();
  t.mass_case = test::gtm_full_fuel();
  t.aero = test::gtm_simulation_model();
  t.velocity_m_s = 40.0;
  t.altitude_m = 1219.2;
  t.fixed_density_kg_m3 = isa(1219.2).density_kg_m3;
  const auto trim = trim_glide(t);
  ASSERT_TRUE(trim);
  EXPECT_GT(trim->alpha_deg, 0.0);
  EXPECT_LT(trim->alpha_deg, 12.0);
  EXPECT_LT(trim->gamma_deg, 0.0);
  // The force balance: lift and drag resolve the weight along and across the path.
  const double qs = 0.5 * *t.fixed_density_kg_m3 * 40.0 * 40.0 * t.reference.area_m2;
  const double weight = t.mass_case.mass_kg * standard_gravity_m_s2;
  EXPECT_NEAR(qs * trim->c_lift, weight * std::cos(trim->gamma_deg * M_PI / 180.0), 1e-8 * weight);
  EXPECT_NEAR(qs * trim->c_drag, -weight * std::sin(trim->gamma_deg * M_PI / 180.0), 1e-8 * weight);

  SimulationInputs in;
  in.reference = t.reference;
  in.mass_case = t.mass_case;
  in.aero = t.aero;
  in.initial = initial_state_from_trim(*trim, t);
  in.controls = ControlSchedule::held({trim->de_deg, 0.0, 0.0});
  in.fixed_density_kg_m3 = t.fixed_density_kg_m3;
  in.duration_s = 10.0;
  in.output_interval_s = 0.5;
  const TimeHistory h = simulate(in);
  for (const auto& r : h.rows) {
    EXPECT_NEAR(r.alpha_deg, trim->alpha_deg, 1e-6) << r.t_s;
    EXPECT_NEAR(r.velocity_m_s, 40.0, 1e-6) << r.t_s;
    EXPECT_NEAR(r.theta_deg, trim->theta_deg, 1e-6) << r.t_s;
    EXPECT_NEAR(r.phi_deg, 0.0, 1e-9) << r.t_s;
  }
  // −Z_aero/W = (L cosα + D sinα)/W = cos(α + γ) = cos θ in the glide.
  EXPECT_NEAR(h.rows.back().load_factor, std::cos(trim->theta_deg * M_PI / 180.0), 1e-8);
  std::cout << "GTM glide trim at 40 m/s: alpha " << trim->alpha_deg << " de " << trim->de_deg << " gamma "
            << trim->gamma_deg << " (" << trim->iterations << " Newton steps)\n";
}

// A manufactured aircraft whose steady spin is known in closed form: the 6-DOF must
// keep it when started on it and return to it when started beside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "analysis/aircraft/units.hpp"
#include "analysis/simulation/sixdof.hpp"

using namespace rotary::analysis;

namespace {

// The equilibrium: a vertical spin (σ = 0) at α0, β = 0, Ω̄0, speed V0, Ixz = 0 and
// the cg at the MRC. With σ = 0 Eq. 13 needs CL = 0, so the only force is drag along
// the velocity, CD = 2mg/(ρSV0²) (Eq. 1), and with β = 0 Eqs. 11–12 need Cl = Cn = 0
// while Eq. 10 fixes Cm0 = K_m Ω̄0² (Ix − Iz) sin 2α0. In that state ω is Ω along
// the velocity, which points down, so the body-axis state is constant: an exact
// equilibrium of the full equations, not only of Eqs. 1–13.
struct SpinDesign {
  double alpha0_deg = 45.0;
  double omega_b_2v0 = 0.2;
  double velocity0_m_s = 30.0;
  double density_kg_m3 = 1.0879;
  ReferenceGeometry reference{2.08751424, 0.5482951614720001, 0.27898344, 0.25};
  MassCase mass{"manufactured", 26.2, 1.655, 6.311, 7.575, 0.0, 0.25, 1219.2};

  [[nodiscard]] double c_drag() const {
    return 2.0 * mass.mass_kg * standard_gravity_m_s2 /
           (density_kg_m3 * reference.area_m2 * velocity0_m_s * velocity0_m_s);
  }
  [[nodiscard]] double cm0() const {
    const double b = reference.span_m;
    const double km = 4.0 / (density_kg_m3 * reference.area_m2 * reference.chord_m * b * b);
    return km * omega_b_2v0 * omega_b_2v0 * (mass.ixx_kg_m2 - mass.izz_kg_m2) *
           std::sin(2.0 * alpha0_deg * rad_per_deg);
  }
};

// Around the equilibrium: static pitch stability, lateral-directional stability in
// β, an autorotative moment about the velocity that pushes Ω̄ back to Ω̄0 (the
// negative Cn slope of a stable mode, Fig. 7), and damping in the oscillatory rates.
class ManufacturedSpin final : public AeroModel {
 public:
  explicit ManufacturedSpin(const SpinDesign& d) : d_(d), cd_(d.c_drag()), cm0_(d.cm0()) {}
  [[nodiscard]] BodyCoefficients coefficients(const FlowState& s) const override {
    const double a = s.alpha_deg * rad_per_deg, b = s.beta_deg * rad_per_deg;
    const double da = a - d_.alpha0_deg * rad_per_deg;
    const double dw = s.omega_b_2v - d_.omega_b_2v0;
    BodyCoefficients c;
    c.cx = -cd_ * std::cos(a) * std::cos(b);
    c.cy = -cd_ * std::sin(b);
    c.cz = -cd_ * std::sin(a) * std::cos(b);
    c.cm = cm0_ + cm_alpha * da + cm_q * s.q_hat;
    c.cl = cl_beta * b - spin_damping * dw * std::cos(a) + cl_p * s.p_hat;
    c.cn = cn_beta * b - spin_damping * dw * std::sin(a) + cn_r * s.r_hat;
    return c;
  }
  static constexpr double cm_alpha = -1.0;  // per rad
  static constexpr double cm_q = -20.0;
  static constexpr double cl_beta = -0.1;
  static constexpr double cn_beta = 0.1;
  static constexpr double spin_damping = 0.5;  // per unit Ω̄
  static constexpr double cl_p = -0.4;
  static constexpr double cn_r = -0.3;

 private:
  SpinDesign d_;
  double cd_;
  double cm0_;
};

SimulationInputs spin_inputs(const SpinDesign& d) {
  SpinMode mode;
  mode.alpha_deg = d.alpha0_deg;
  mode.omega_b_2v = d.omega_b_2v0;
  mode.velocity_m_s = d.velocity0_m_s;
  SimulationInputs in;
  in.reference = d.reference;
  in.mass_case = d.mass;
  in.aero = std::make_shared<const ManufacturedSpin>(d);
  in.initial = initial_state_on_mode(mode, d.reference, 1219.2, 30.0);
  in.fixed_density_kg_m3 = d.density_kg_m3;
  in.duration_s = 30.0;
  in.output_interval_s = 0.1;
  return in;
}

}  // namespace

// Started exactly on it the motion is the spin: body-axis state constant, only the
// heading turning. RK4 keeps the rotation axis of a constant ω exactly (its update
// is a polynomial in that one rotation), so what remains is rounding.
TEST(SixDofSpin, StartedOnAKnownSteadySpinItStaysThere) {
  const SpinDesign d;
  const TimeHistory h = simulate(spin_inputs(d));
  double worst_alpha = 0, worst_beta = 0, worst_w = 0, worst_v = 0;
  for (const auto& r : h.rows) {
    worst_alpha = std::max(worst_alpha, std::abs(r.alpha_deg - d.alpha0_deg));
    worst_beta = std::max(worst_beta, std::abs(r.beta_deg));
    worst_w = std::max(worst_w, std::abs(r.omega_b_2v - d.omega_b_2v0));
    worst_v = std::max(worst_v, std::abs(r.velocity_m_s - d.velocity0_m_s) / d.velocity0_m_s);
  }
  EXPECT_LE(worst_alpha, 1e-9);
  EXPECT_LE(worst_beta, 1e-9);
  EXPECT_LE(worst_w, 1e-11);
  EXPECT_LE(worst_v, 1e-11);
  // Descending at V0 and turning at Ω = 2V0Ω̄0/b about the vertical.
  const auto& end = h.rows.back();
  EXPECT_NEAR(h.rows.front().altitude_m - end.altitude_m, d.velocity0_m_s * 30.0, 1e-6);
  EXPECT_NEAR(end.omega_rad_s, 2.0 * d.velocity0_m_s * d.omega_b_2v0 / d.reference.span_m, 1e-9);
  std::cout << "on the spin: worst |dalpha| " << worst_alpha << " rad_per_deg, |beta| " << worst_beta
            << " rad_per_deg, |dOmega_bar| " << worst_w << ", |dV|/V " << worst_v << "\n";
}

// Started beside it (α 5° high, Ω̄ 15% low, β 3°, a 10% slower fall) it must come
// back: the perturbation decays, to under 1% of its start within 60 s.
TEST(SixDofSpin, StartedNearAKnownSteadySpinItConverges) {
  const SpinDesign d;
  SimulationInputs in = spin_inputs(d);
  SpinMode off;
  off.alpha_deg = d.alpha0_deg + 5.0;
  off.beta_deg = 3.0;
  off.omega_b_2v = 0.85 * d.omega_b_2v0;
  off.velocity_m_s = 0.9 * d.velocity0_m_s;
  in.initial = initial_state_on_mode(off, d.reference, 1219.2);
  in.duration_s = 60.0;
  const TimeHistory h = simulate(in);
  const auto& end = h.rows.back();
  EXPECT_NEAR(end.alpha_deg, d.alpha0_deg, 0.05);
  EXPECT_NEAR(end.beta_deg, 0.0, 0.03);
  EXPECT_NEAR(end.omega_b_2v, d.omega_b_2v0, 0.01 * 0.15 * d.omega_b_2v0);
  EXPECT_NEAR(end.velocity_m_s, d.velocity0_m_s, 0.01 * 0.1 * d.velocity0_m_s);
  for (std::size_t i = 0; i < h.rows.size(); i += 50) {
    const auto& r = h.rows[i];
    std::cout << "t " << r.t_s << " alpha " << r.alpha_deg << " beta " << r.beta_deg << " wbar " << r.omega_b_2v
              << " V " << r.velocity_m_s << "\n";
  }
}

// The manufactured model is smooth, so the fixed-step RK4 must show its order:
// halving the step divides the global error by 2⁴ = 16 (asymptotically; 10–22 allows
// for the next-order term at these steps). The reference is dopri5 at 1e-12.
TEST(SixDofSpin, Rk4ConvergesAtFourthOrderOnASmoothModel) {
  const SpinDesign d;
  SimulationInputs in = spin_inputs(d);
  SpinMode off;
  off.alpha_deg = d.alpha0_deg + 5.0;
  off.beta_deg = 3.0;
  off.omega_b_2v = 0.85 * d.omega_b_2v0;
  off.velocity_m_s = 0.9 * d.velocity0_m_s;
  in.initial = initial_state_on_mode(off, d.reference, 1219.2);
  in.duration_s = 5.0;
  in.output_interval_s = 0.5;
  in.stepper = Stepper::dopri5;
  in.abs_tolerance = 1e-12;
  in.rel_tolerance = 1e-12;
  const TimeHistory ref = simulate(in);
  const auto error_at = [&](double step_s) {
    in.stepper = Stepper::rk4;
    in.step_s = step_s;
    const TimeHistory h = simulate(in);
    const auto& a = h.rows.back();
    const auto& b = ref.rows.back();
    return std::abs(a.alpha_deg - b.alpha_deg) + std::abs(a.beta_deg - b.beta_deg) + std::abs(a.p_rad_s - b.p_rad_s) +
           std::abs(a.q_rad_s - b.q_rad_s) + std::abs(a.r_rad_s - b.r_rad_s);
  };
  const double coarse = error_at(1.0 / 30.0);
  const double fine = error_at(1.0 / 60.0);
  EXPECT_GT(coarse / fine, 10.0) << coarse << " " << fine;
  EXPECT_LT(coarse / fine, 22.0) << coarse << " " << fine;
  std::cout << "rk4 error at 30 Hz " << coarse << ", at 60 Hz " << fine << ", ratio " << coarse / fine << "\n";
}

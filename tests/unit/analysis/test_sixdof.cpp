// The 6-DOF equations against what physics fixes without them: a torque-free body
// keeps its energy and angular momentum, a drag-only body falls at its terminal
// speed, and a manufactured aircraft with a known steady spin keeps it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "analysis/aircraft/units.hpp"
#include "analysis/atmosphere/atmosphere.hpp"
#include "analysis/simulation/sixdof.hpp"
#include "tests/support/simple_aero.hpp"

using namespace rotary::analysis;

namespace {

using rotary::test::DragOnly;
using rotary::test::ZeroAero;

Eigen::Vector3d angular_momentum_ned(const TimeHistoryRow& r, const MassCase& m) {
  Eigen::Matrix3d inertia;
  inertia << m.ixx_kg_m2, 0, -m.ixz_kg_m2, 0, m.iyy_kg_m2, 0, -m.ixz_kg_m2, 0, m.izz_kg_m2;
  const Eigen::Quaterniond q(r.quaternion[0], r.quaternion[1], r.quaternion[2], r.quaternion[3]);
  return q.toRotationMatrix() * (inertia * Eigen::Vector3d(r.p_rad_s, r.q_rad_s, r.r_rad_s));
}

double rotational_energy(const TimeHistoryRow& r, const MassCase& m) {
  const Eigen::Vector3d w(r.p_rad_s, r.q_rad_s, r.r_rad_s);
  return 0.5 * (m.ixx_kg_m2 * w.x() * w.x() + m.iyy_kg_m2 * w.y() * w.y() + m.izz_kg_m2 * w.z() * w.z()) -
         m.ixz_kg_m2 * w.x() * w.z();
}

SimulationInputs torque_free(Stepper stepper) {
  SimulationInputs in;
  in.reference = {1.0, 1.0, 1.0, 0.25};
  // Ixz ≠ 0 and Ix, Iy, Iz distinct: the body axes are not principal axes and the
  // rates (below) are about none of them, so ω tumbles through all three axes.
  in.mass_case = {"tumbler", 10.0, 2.0, 5.0, 6.0, 0.8, 0.25, 1000.0};
  in.aero = std::make_shared<const ZeroAero>();
  in.initial.altitude_m = 1000.0;
  in.initial.phi_deg = 10.0;
  in.initial.theta_deg = 20.0;
  in.initial.psi_deg = 30.0;
  in.initial.p_rad_s = 1.5;
  in.initial.q_rad_s = 0.3;
  in.initial.r_rad_s = 0.8;
  in.duration_s = 100.0;
  in.output_interval_s = 0.5;
  in.stepper = stepper;
  in.abs_tolerance = 1e-13;
  in.rel_tolerance = 1e-13;
  in.fixed_density_kg_m3 = 1.0;
  return in;
}

struct Drift {
  double energy = 0.0;
  double momentum = 0.0;
  double quaternion = 0.0;
};

Drift drift_of(const TimeHistory& h, const MassCase& m) {
  const double e0 = rotational_energy(h.rows.front(), m);
  const Eigen::Vector3d h0 = angular_momentum_ned(h.rows.front(), m);
  Drift d;
  for (const auto& r : h.rows) {
    d.energy = std::max(d.energy, std::abs(rotational_energy(r, m) - e0) / e0);
    d.momentum = std::max(d.momentum, (angular_momentum_ned(r, m) - h0).norm() / h0.norm());
    d.quaternion = std::max(d.quaternion, std::abs(r.quaternion_norm_error));
  }
  return d;
}

}  // namespace

TEST(ControlSchedule, IsLinearBetweenKnotsAndHeldBeyondThem) {
  const ControlSchedule s({{1.0, {0, 0, 0}}, {3.0, {-20, 10, -30}}});
  EXPECT_DOUBLE_EQ(s.at(0.0).de_deg, 0.0);
  EXPECT_DOUBLE_EQ(s.at(2.0).de_deg, -10.0);
  EXPECT_DOUBLE_EQ(s.at(2.5).da_deg, 7.5);
  EXPECT_DOUBLE_EQ(s.at(9.0).dr_deg, -30.0);
  EXPECT_DOUBLE_EQ(ControlSchedule().at(5.0).de_deg, 0.0);
  EXPECT_THROW(ControlSchedule({{1.0, {}}, {1.0, {}}}), std::invalid_argument);
}

// With no aerodynamic moment and gravity acting at the cg, ½ωᵀIω and the inertial
// angular momentum R·Iω are invariants of the exact motion; what changes is
// integration error only. At 1e-13 tolerances dopri5's global error over 100 s
// (about 25 tumbling periods) is orders below 1e-9.
TEST(SixDof, TorqueFreeTumblingConservesEnergyAndAngularMomentum) {
  const SimulationInputs in = torque_free(Stepper::dopri5);
  const TimeHistory h = simulate(in);
  ASSERT_EQ(h.rows.size(), 201u);
  const Drift d = drift_of(h, in.mass_case);
  EXPECT_LE(d.energy, 1e-9);
  EXPECT_LE(d.momentum, 1e-9);
  EXPECT_LE(d.quaternion, 1e-9);
  // The motion is a real tumble: the body rates change a lot.
  double p_min = 1e9, p_max = -1e9;
  for (const auto& r : h.rows) p_min = std::min(p_min, r.p_rad_s), p_max = std::max(p_max, r.p_rad_s);
  EXPECT_GT(p_max - p_min, 0.1);
  std::cout << "torque-free, dopri5 1e-13: energy drift " << d.energy << ", momentum drift " << d.momentum << ", |q|-1 "
            << d.quaternion << ", steps " << h.steps << "\n";
}

// RK4's local error is O((|ω|h)⁵) per step, so 12000 steps at |ω|h ≈ 0.015 give at
// most ~12000 · 0.015⁵ ≈ 1e-5 (errors of a conserved quantity do not all add up).
TEST(SixDof, TorqueFreeTumblingWithRk4At120HzStaysWithinItsTruncationError) {
  const SimulationInputs in = torque_free(Stepper::rk4);
  const TimeHistory h = simulate(in);
  const Drift d = drift_of(h, in.mass_case);
  const double omega_h = 1.8 * in.step_s;
  const double bound = (in.duration_s / in.step_s) * std::pow(omega_h, 5);
  EXPECT_LE(d.energy, bound);
  EXPECT_LE(d.momentum, bound);
  EXPECT_LE(d.quaternion, 1e-9);
  std::cout << "torque-free, rk4 120 Hz: energy drift " << d.energy << ", momentum drift " << d.momentum << " (bound "
            << bound << ")\n";
}

// Falling with drag only, the speed settles to √(2mg/(ρSCD)) at the local density.
// ρ grows as the body descends, so the terminal speed falls and the body lags it:
// with dV/dt = g(1 − V²/Vt²) and Vt ∝ ρ^−½, V − Vt → Vt³/(4gH) (H = −ρ/(dρ/dh),
// the local density scale height). The test checks that lag to 10%, i.e. the speed
// to ~5e-6 of Vt, far inside what a wrong density, drag or gravity would give.
TEST(SixDof, DragOnlyBodyFallsAtItsTerminalVelocity) {
  SimulationInputs in;
  in.reference = {1.0, 1.0, 1.0, 0.25};
  in.mass_case = {"ball", 1.0, 0.1, 0.1, 0.1, 0.0, 0.25, 3000.0};
  const double cd = 1.0;
  in.aero = std::make_shared<const DragOnly>(cd);
  // Level attitude, the velocity along body z: straight down.
  in.initial.altitude_m = 3000.0;
  in.initial.velocity_m_s = 1.0;
  in.initial.alpha_deg = 90.0;
  in.duration_s = 60.0;
  in.output_interval_s = 1.0;
  in.stepper = Stepper::dopri5;
  in.abs_tolerance = 1e-12;
  in.rel_tolerance = 1e-12;
  const TimeHistory h = simulate(in);
  const auto& end = h.rows.back();
  const double rho = isa(end.altitude_m).density_kg_m3;
  const double terminal = std::sqrt(2.0 * in.mass_case.mass_kg * standard_gravity_m_s2 / (rho * cd));
  const double dh = 1.0;
  const double scale_height =
      rho * 2.0 * dh / (isa(end.altitude_m - dh).density_kg_m3 - isa(end.altitude_m + dh).density_kg_m3);
  const double lag = std::pow(terminal, 3) / (4.0 * standard_gravity_m_s2 * scale_height);
  EXPECT_NEAR(end.velocity_m_s - terminal, lag, 0.1 * lag);
  EXPECT_NEAR(end.alpha_deg, 90.0, 1e-9);
  EXPECT_NEAR(end.north_m, 0.0, 1e-9);
  std::cout << "drag only: V " << end.velocity_m_s << " m/s, terminal " << terminal << " m/s, relative error "
            << (end.velocity_m_s - terminal) / terminal << " (predicted lag " << lag / terminal << ")\n";
}

// On a mode: V along NED down, ω along V with |ω| = 2VΩ̄/b, the filter at that Ω.
TEST(SixDof, AnInitialStateOnAModeFallsStraightDownSpinningAboutItsVelocity) {
  SpinMode m;
  m.alpha_deg = 40.0;
  m.beta_deg = -6.0;
  m.omega_b_2v = 0.15;
  m.velocity_m_s = 30.0;
  const ReferenceGeometry ref{2.0, 0.5, 0.25, 0.25};
  const InitialState s = initial_state_on_mode(m, ref, 1000.0, 70.0);
  const SixDofState x = initial_vector(s);
  const Eigen::Quaterniond q(x[sx::q0], x[sx::q1], x[sx::q2], x[sx::q3]);
  const Eigen::Vector3d v_body(x[sx::u_m_s], x[sx::v_m_s], x[sx::w_m_s]);
  const Eigen::Vector3d w_body(x[sx::p_rad_s], x[sx::q_rad_s], x[sx::r_rad_s]);
  const Eigen::Vector3d v_ned = q.toRotationMatrix() * v_body;
  EXPECT_NEAR(v_ned.x(), 0.0, 1e-12);
  EXPECT_NEAR(v_ned.y(), 0.0, 1e-12);
  EXPECT_NEAR(v_ned.z(), 30.0, 1e-12);
  const double omega = 2.0 * 30.0 * 0.15 / 2.0;
  EXPECT_NEAR((w_body - omega * v_body / 30.0).norm(), 0.0, 1e-12);
  EXPECT_NEAR(x[sx::omega_filtered_rad_s], omega, 1e-12);
  EXPECT_NEAR(std::atan2(v_body.z(), v_body.x()) / rad_per_deg, 40.0, 1e-12);
  EXPECT_NEAR(std::asin(v_body.y() / 30.0) / rad_per_deg, -6.0, 1e-12);
  EXPECT_NEAR(s.psi_deg, 70.0, 0.0);
  EXPECT_NEAR(-x[sx::down_m], 1000.0, 0.0);
}

namespace {

class NanAfter final : public AeroModel {
 public:
  [[nodiscard]] BodyCoefficients coefficients(const FlowState& s) const override {
    return {s.alpha_deg > 45.0 ? std::nan("") : 0.0, 0, 0, 0, 0, 0};
  }
};

}  // namespace

TEST(SixDof, RejectsUnusableInputsAndStopsAtANonFiniteState) {
  SimulationInputs in = torque_free(Stepper::rk4);
  in.step_s = 0.0;
  EXPECT_THROW(simulate(in), std::invalid_argument);
  in = torque_free(Stepper::rk4);
  in.mass_case.ixz_kg_m2 = 5.0;  // Ixz² > Ix·Iz: no body has that tensor
  EXPECT_THROW(simulate(in), std::invalid_argument);
  in = torque_free(Stepper::rk4);
  in.aero = nullptr;
  EXPECT_THROW(simulate(in), std::invalid_argument);

  // Level, falling from 10 m/s forward flight: α passes 45° and the model fails.
  in = torque_free(Stepper::rk4);
  in.aero = std::make_shared<const NanAfter>();
  in.initial = InitialState{};
  in.initial.altitude_m = 1000.0;
  in.initial.velocity_m_s = 10.0;
  in.duration_s = 10.0;
  const TimeHistory h = simulate(in);
  ASSERT_TRUE(h.diverged_at_s);
  // tan α = g t / 10 reaches 1 at about 1.02 s.
  EXPECT_NEAR(*h.diverged_at_s, 10.0 / standard_gravity_m_s2, 0.02);
  EXPECT_LT(h.rows.back().t_s, *h.diverged_at_s);
  EXPECT_GT(h.rows.back().alpha_deg, 40.0);
}

// Both steppers end on the duration: 30 s at 0.05 s is 601 rows, the last at 30 s
// (accumulated times compared with the end can lose the last output).
TEST(SixDof, TheHistoryEndsAtTheDurationWithEitherStepper) {
  for (const Stepper s : {Stepper::rk4, Stepper::dopri5}) {
    SimulationInputs in = torque_free(s);
    in.abs_tolerance = in.rel_tolerance = 1e-8;
    in.duration_s = 30.0;
    in.output_interval_s = 0.05;
    const TimeHistory h = simulate(in);
    ASSERT_EQ(h.rows.size(), 601u);
    EXPECT_NEAR(h.rows.back().t_s, 30.0, 1e-9);
    EXPECT_NEAR(h.rows[300].t_s, 15.0, 1e-9);
  }
}

#include "analysis/simulation/sixdof_dynamics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/aircraft/units.hpp"
#include "analysis/atmosphere/atmosphere.hpp"

namespace rotary::analysis {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Below this airspeed α, β and Ω̄ are undefined; the body then has no aerodynamics
// rather than a division by zero (only a test starting from rest gets here).
constexpr double min_airspeed_m_s = 1e-6;
// The quaternion is integrated as four free numbers; the derivative uses it
// normalised (so a norm error never scales the physics) and adds k(1 − |q|²)q,
// which pulls the norm back to 1 with time constant 1/(2k) without disturbing the
// adaptive stepper's error control the way a renormalisation between steps would.
// k is far below RK4's stability limit at 120 Hz (~160 s⁻¹).
constexpr double quaternion_norm_gain_per_s = 1.0;

Eigen::Quaterniond attitude(const SixDofState& x) {
  return Eigen::Quaterniond(x[sx::q0], x[sx::q1], x[sx::q2], x[sx::q3]).normalized();
}

Mat3 to_mat(const std::array<double, 9>& a) {
  Mat3 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = a[static_cast<std::size_t>(3 * i + j)];
  }
  return m;
}

}  // namespace

BodyCoefficients coefficients_about_cg(const AeroModel& aero, const FlowState& flow, const ReferenceGeometry& ref,
                                       const MassCase& mass_case) {
  BodyCoefficients k = aero.coefficients(flow);
  const double delta = mass_case.cg_x_frac_chord - ref.mrc_x_frac_chord;
  k.cm -= delta * k.cz;
  k.cn += delta * (ref.chord_m / ref.span_m) * k.cy;
  return k;
}

ControlSchedule::ControlSchedule(std::vector<ControlKnot> knots) : knots_(std::move(knots)) {
  for (std::size_t i = 1; i < knots_.size(); ++i) {
    if (!(knots_[i].t_s > knots_[i - 1].t_s)) throw std::invalid_argument("control schedule: times must increase");
  }
}

ControlSetting ControlSchedule::at(double t_s) const {
  if (knots_.empty()) return {};
  if (t_s <= knots_.front().t_s) return knots_.front().controls;
  if (t_s >= knots_.back().t_s) return knots_.back().controls;
  const auto hi =
      std::upper_bound(knots_.begin(), knots_.end(), t_s, [](double t, const ControlKnot& k) { return t < k.t_s; });
  const auto lo = hi - 1;
  const double f = (t_s - lo->t_s) / (hi->t_s - lo->t_s);
  const auto mix = [f](double a, double b) { return a + f * (b - a); };
  return {mix(lo->controls.de_deg, hi->controls.de_deg), mix(lo->controls.da_deg, hi->controls.da_deg),
          mix(lo->controls.dr_deg, hi->controls.dr_deg)};
}

SixDofSystem::SixDofSystem(SixDofParameters p) : p_(std::move(p)) {
  const auto& m = p_.mass_case;
  if (!(m.mass_kg > 0.0)) throw std::invalid_argument("6-DOF: mass must be positive");
  if (!p_.aero) throw std::invalid_argument("6-DOF: no aerodynamic model");
  if (!(p_.filter_time_constant_s > 0.0)) throw std::invalid_argument("6-DOF: filter time constant must be positive");
  Mat3 inertia;
  inertia << m.ixx_kg_m2, 0.0, -m.ixz_kg_m2, 0.0, m.iyy_kg_m2, 0.0, -m.ixz_kg_m2, 0.0, m.izz_kg_m2;
  // A physical tensor is positive definite (and obeys the triangle inequalities);
  // anything else cannot be inverted into a motion.
  if (Eigen::SelfAdjointEigenSolver<Mat3>(inertia).eigenvalues().minCoeff() <= 0.0) {
    throw std::invalid_argument("6-DOF: inertia tensor is not positive definite");
  }
  const Mat3 inv = inertia.inverse();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      inertia_[static_cast<std::size_t>(3 * i + j)] = inertia(i, j);
      inv_inertia_[static_cast<std::size_t>(3 * i + j)] = inv(i, j);
    }
  }
}

double SixDofSystem::density_at(double altitude_m) const {
  return p_.fixed_density_kg_m3 ? *p_.fixed_density_kg_m3 : isa(altitude_m).density_kg_m3;
}

FlightCondition SixDofSystem::condition(const SixDofState& x, double t_s) const {
  FlightCondition c;
  const Vec3 vel(x[sx::u_m_s], x[sx::v_m_s], x[sx::w_m_s]);
  c.density_kg_m3 = density_at(-x[sx::down_m]);
  c.velocity_m_s = vel.norm();
  c.flow = flow(x, t_s);
  if (c.velocity_m_s < min_airspeed_m_s) return c;
  const double speed = c.velocity_m_s;
  const Vec3 omega(x[sx::p_rad_s], x[sx::q_rad_s], x[sx::r_rad_s]);
  c.alpha_rad = c.flow.alpha_deg * rad_per_deg;
  c.beta_rad = c.flow.beta_deg * rad_per_deg;
  c.omega_wind_rad_s = omega.dot(vel) / speed;
  const auto& ref = p_.reference;
  const BodyCoefficients k = coefficients_about_cg(*p_.aero, c.flow, ref, p_.mass_case);
  c.coefficients = k;
  const double qs = 0.5 * c.density_kg_m3 * speed * speed * ref.area_m2;
  c.aero_force_n = {qs * k.cx, qs * k.cy, qs * k.cz};
  c.aero_moment_n_m = {qs * ref.span_m * k.cl, qs * ref.chord_m * k.cm, qs * ref.span_m * k.cn};
  c.load_factor = -c.aero_force_n[2] / (p_.mass_case.mass_kg * standard_gravity_m_s2);
  return c;
}

FlowState SixDofSystem::flow(const SixDofState& x, double t_s) const {
  FlowState f;
  f.controls = p_.controls.at(t_s);
  const Vec3 vel(x[sx::u_m_s], x[sx::v_m_s], x[sx::w_m_s]);
  const double speed = vel.norm();
  if (speed < min_airspeed_m_s) return f;
  const Vec3 omega(x[sx::p_rad_s], x[sx::q_rad_s], x[sx::r_rad_s]);
  const double alpha_rad = std::atan2(vel.z(), vel.x());
  const double sb = std::clamp(vel.y() / speed, -1.0, 1.0);
  const double beta_rad = std::asin(sb);
  const auto& ref = p_.reference;
  const double omega_f = x[sx::omega_filtered_rad_s];
  // The sines and cosines from the velocity itself (cos β = √(u² + w²)/V): four
  // trigonometric calls fewer per evaluation, which pays for the envelope check.
  const double uw = std::hypot(vel.x(), vel.z());
  const double ca = uw > 0.0 ? vel.x() / uw : 1.0;
  const double sa = uw > 0.0 ? vel.z() / uw : 0.0;
  const double cb = uw / speed;
  f.alpha_deg = alpha_rad * deg_per_rad;
  f.beta_deg = beta_rad * deg_per_rad;
  f.omega_b_2v = omega_f * ref.span_m / (2.0 * speed);
  // Eqs. 14–16: the dynamic derivatives see only what is left of the body rates
  // once the steady (filtered) rotation about the velocity vector is taken out.
  f.p_hat = (omega.x() - omega_f * cb * ca) * ref.span_m / (2.0 * speed);
  f.q_hat = (omega.y() - omega_f * sb) * ref.chord_m / (2.0 * speed);
  f.r_hat = (omega.z() - omega_f * cb * sa) * ref.span_m / (2.0 * speed);
  return f;
}

void SixDofSystem::operator()(const SixDofState& x, SixDofState& dxdt, double t_s) const {
  const FlightCondition c = condition(x, t_s);
  const Eigen::Quaterniond q = attitude(x);
  const Mat3 body_to_ned = q.toRotationMatrix();
  const Vec3 vel(x[sx::u_m_s], x[sx::v_m_s], x[sx::w_m_s]);
  const Vec3 omega(x[sx::p_rad_s], x[sx::q_rad_s], x[sx::r_rad_s]);
  const double mass = p_.mass_case.mass_kg;

  const Vec3 pos_dot = body_to_ned * vel;
  const Vec3 gravity_b = body_to_ned.transpose() * Vec3(0.0, 0.0, standard_gravity_m_s2);
  const Vec3 force(c.aero_force_n[0], c.aero_force_n[1], c.aero_force_n[2]);
  const Vec3 vel_dot = force / mass + gravity_b - omega.cross(vel);
  const Mat3 inertia = to_mat(inertia_);
  const Vec3 moment(c.aero_moment_n_m[0], c.aero_moment_n_m[1], c.aero_moment_n_m[2]);
  const Vec3 omega_dot = to_mat(inv_inertia_) * (moment - omega.cross(inertia * omega));

  // q̇ = ½ q ⊗ (0, ω) on the stored (unnormalised) q, plus the norm correction.
  const Eigen::Quaterniond raw(x[sx::q0], x[sx::q1], x[sx::q2], x[sx::q3]);
  const Eigen::Quaterniond rate = raw * Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z());
  const double pull = quaternion_norm_gain_per_s * (1.0 - raw.squaredNorm());

  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    dxdt[sx::north_m + k] = pos_dot[i];
    dxdt[sx::u_m_s + k] = vel_dot[i];
    dxdt[sx::p_rad_s + k] = omega_dot[i];
  }
  dxdt[sx::q0] = 0.5 * rate.w() + pull * raw.w();
  dxdt[sx::q1] = 0.5 * rate.x() + pull * raw.x();
  dxdt[sx::q2] = 0.5 * rate.y() + pull * raw.y();
  dxdt[sx::q3] = 0.5 * rate.z() + pull * raw.z();
  dxdt[sx::omega_filtered_rad_s] = (c.omega_wind_rad_s - x[sx::omega_filtered_rad_s]) / p_.filter_time_constant_s;
}

}  // namespace rotary::analysis

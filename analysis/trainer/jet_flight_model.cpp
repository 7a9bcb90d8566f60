#include "analysis/trainer/jet_flight_model.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/aircraft/units.hpp"
#include "analysis/atmosphere/atmosphere.hpp"
#include "analysis/simulation/sixdof_dynamics.hpp"
#include "analysis/trainer/trainer_parameters.hpp"

namespace rotary::analysis {
namespace {

constexpr double rho0_kg_m3 = 1.225;
constexpr double g = standard_gravity_m_s2;

struct Rates {
  double v, gamma, alpha, q, phi, p, psi, h, north, east;
};

Rates rates(const JetFlightInputs& in, const JetFlightState& s, double de_deg, double lateral) {
  const JetAeroParameters& a = *in.aero;
  const JetForces f = jet_forces(in, s, de_deg);
  const double m = in.mass_kg;
  const double v = std::max(s.v_m_s, 5.0);  // the model is for flight: never a standstill
  const double normal = f.lift_n + f.thrust_n * std::sin(s.alpha_rad);
  Rates r{};
  r.v = (f.thrust_n * std::cos(s.alpha_rad) - f.drag_n) / m - g * std::sin(s.gamma_rad);
  r.gamma = normal * std::cos(s.phi_rad) / (m * v) - g * std::cos(s.gamma_rad) / v;
  r.psi = normal * std::sin(s.phi_rad) / (m * v * std::max(0.05, std::cos(s.gamma_rad)));
  r.alpha = s.q_rad_s - (normal / (m * v) - g * std::cos(s.gamma_rad) * std::cos(s.phi_rad) / v);
  r.q = f.moment_n_m / in.iyy_kg_m2;
  r.p = (a.roll_rate_max_deg_s * rad_per_deg * std::clamp(lateral, -1.0, 1.0) - s.p_rad_s) / a.roll_time_constant_s;
  r.phi = s.p_rad_s;
  r.h = v * std::sin(s.gamma_rad);
  r.north = v * std::cos(s.gamma_rad) * std::cos(s.psi_rad);
  r.east = v * std::cos(s.gamma_rad) * std::sin(s.psi_rad);
  return r;
}

JetFlightState advanced(const JetFlightState& s, const Rates& r, double dt) {
  JetFlightState o = s;
  o.v_m_s += r.v * dt;
  o.gamma_rad += r.gamma * dt;
  o.alpha_rad += r.alpha * dt;
  o.q_rad_s += r.q * dt;
  o.phi_rad += r.phi * dt;
  o.p_rad_s += r.p * dt;
  o.psi_rad += r.psi * dt;
  o.altitude_m += r.h * dt;
  o.north_m += r.north * dt;
  o.east_m += r.east * dt;
  return o;
}

}  // namespace

double jet_lift_coefficient(const JetAeroParameters& a, double alpha_deg) {
  const double linear = a.cl_alpha_per_deg * (alpha_deg - a.alpha_zero_lift_deg);
  if (alpha_deg <= a.alpha_stall_deg) return std::clamp(linear, -a.cl_max, a.cl_max);
  const double at_stall = std::min(a.cl_max, a.cl_alpha_per_deg * (a.alpha_stall_deg - a.alpha_zero_lift_deg));
  return std::max(0.0, at_stall - 0.02 * (alpha_deg - a.alpha_stall_deg));
}

JetForces jet_forces(const JetFlightInputs& in, const JetFlightState& s, double de_deg) {
  const JetAeroParameters& a = *in.aero;
  const double rho = isa(std::clamp(s.altitude_m, -1000.0, 20000.0)).density_kg_m3;
  const double v = std::max(s.v_m_s, 5.0);
  const double qbar = 0.5 * rho * v * v;
  const double alpha_deg = s.alpha_rad * deg_per_rad;
  const double cl = jet_lift_coefficient(a, alpha_deg);
  const double past_stall = std::max(0.0, std::sin(s.alpha_rad) - std::sin(a.alpha_stall_deg * rad_per_deg));
  const double cd = a.cd0 + a.induced_k * cl * cl + 1.2 * past_stall * past_stall;
  const double qhat = s.q_rad_s * in.reference.chord_m / (2.0 * v);
  const double cm = a.cm0 + a.cm_alpha_per_deg * alpha_deg + a.cm_q * qhat + a.cm_de_per_deg * de_deg;
  JetForces f;
  f.lift_n = qbar * in.reference.area_m2 * cl;
  f.drag_n = qbar * in.reference.area_m2 * cd;
  f.thrust_n = a.idle_thrust_n * rho / rho0_kg_m3;
  f.moment_n_m = qbar * in.reference.area_m2 * in.reference.chord_m * cm;
  f.load_factor = (f.lift_n + f.thrust_n * std::sin(s.alpha_rad)) / (in.mass_kg * g);
  return f;
}

void step_jet(const JetFlightInputs& in, JetFlightState& s, double de_deg, double lateral, double dt_s) {
  const Rates k1 = rates(in, s, de_deg, lateral);
  const Rates k2 = rates(in, advanced(s, k1, 0.5 * dt_s), de_deg, lateral);
  s = advanced(s, k2, dt_s);
  s.phi_rad = std::remainder(s.phi_rad, two_pi);
  s.psi_rad = std::remainder(s.psi_rad, two_pi);
}

bool trim_jet_level(const JetFlightInputs& in, double v_m_s, double altitude_m, double& alpha_deg, double& de_deg) {
  const JetAeroParameters& a = *in.aero;
  const double rho = isa(std::clamp(altitude_m, -1000.0, 20000.0)).density_kg_m3;
  const double cl = in.mass_kg * g / (0.5 * rho * v_m_s * v_m_s * in.reference.area_m2);
  const double cl_stall = std::min(a.cl_max, a.cl_alpha_per_deg * (a.alpha_stall_deg - a.alpha_zero_lift_deg));
  if (!(cl < cl_stall)) return false;
  alpha_deg = a.alpha_zero_lift_deg + cl / a.cl_alpha_per_deg;
  de_deg = -(a.cm0 + a.cm_alpha_per_deg * alpha_deg) / a.cm_de_per_deg;
  return true;
}

}  // namespace rotary::analysis

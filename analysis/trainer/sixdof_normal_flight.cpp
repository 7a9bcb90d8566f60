#include "analysis/trainer/sixdof_normal_flight.hpp"

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include <cmath>

#include "analysis/simulation/glide_trim.hpp"
#include "analysis/simulation/sixdof.hpp"

namespace rotary::analysis {

SixDofNormalFlight::SixDofNormalFlight(SixDofParameters p) : system_(std::move(p)) {}

bool SixDofNormalFlight::start(TrainerState& s, double tas_m_s, double altitude_m, double psi_deg, double& de_deg) {
  const SixDofParameters& p = system_.parameters();
  GlideTrimInputs t;
  t.reference = p.reference;
  t.mass_case = p.mass_case;
  t.aero = p.aero;
  t.velocity_m_s = tas_m_s;
  t.altitude_m = altitude_m;
  const auto trim = trim_glide(t);
  if (!trim) return false;
  de_deg = trim->de_deg;
  const SixDofState x = initial_vector(initial_state_from_trim(*trim, t, psi_deg));
  std::copy(x.begin(), x.end(), s.sixdof.begin());
  s.sixdof_valid = true;
  show(s);
  return true;
}

void SixDofNormalFlight::step(TrainerState& s, const ControlSetting& surfaces, double dt_s) {
  system_.set_controls(ControlSchedule::held(surfaces));
  SixDofState x;
  std::copy(s.sixdof.begin(), s.sixdof.end(), x.begin());
  boost::numeric::odeint::runge_kutta4<SixDofState> rk4;
  const auto rhs = [this](const SixDofState& state, SixDofState& dxdt, double t) { system_(state, dxdt, t); };
  rk4.do_step(rhs, x, s.t_s, dt_s);
  // Keep the attitude quaternion on the unit sphere (RK4 drifts off it slowly).
  const double n =
      std::sqrt(x[sx::q0] * x[sx::q0] + x[sx::q1] * x[sx::q1] + x[sx::q2] * x[sx::q2] + x[sx::q3] * x[sx::q3]);
  for (auto i : {sx::q0, sx::q1, sx::q2, sx::q3}) x[i] /= n;
  std::copy(x.begin(), x.end(), s.sixdof.begin());
  show(s);
}

void SixDofNormalFlight::resume(TrainerState& s) {
  InitialState i;
  i.north_m = s.north_m;
  i.east_m = s.east_m;
  i.altitude_m = s.altitude_m;
  i.velocity_m_s = s.tas_m_s;
  i.alpha_deg = s.alpha_deg;
  i.beta_deg = s.beta_deg;
  i.phi_deg = s.phi_deg;
  i.theta_deg = s.theta_deg;
  i.psi_deg = s.psi_deg;
  const SixDofState x = initial_vector(i);
  std::copy(x.begin(), x.end(), s.sixdof.begin());
  s.sixdof_valid = true;
}

void SixDofNormalFlight::show(TrainerState& s) const {
  SixDofState x;
  std::copy(s.sixdof.begin(), s.sixdof.end(), x.begin());
  const TimeHistoryRow r = history_row(system_, x, s.t_s);
  s.alpha_deg = r.alpha_deg;
  s.beta_deg = r.beta_deg;
  s.phi_deg = r.phi_deg;
  s.theta_deg = r.theta_deg;
  s.psi_deg = r.psi_deg;
  s.tas_m_s = r.velocity_m_s;
  s.altitude_m = r.altitude_m;
  s.north_m = r.north_m;
  s.east_m = r.east_m;
  s.load_factor = r.load_factor;
}

}  // namespace rotary::analysis

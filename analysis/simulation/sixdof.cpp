#include "analysis/simulation/sixdof.hpp"

#include <Eigen/Geometry>
#include <algorithm>
// Odeint's steppers keep default-constructed scratch states that g++ 12 flags as
// maybe-uninitialized once inlined (they are resized and written before any read).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint.hpp>
#pragma GCC diagnostic pop
#include <cmath>
#include <functional>
#include <stdexcept>

#include "analysis/aircraft/units.hpp"
#include "analysis/text/enum_names.hpp"

namespace rotary::analysis {
namespace {

namespace odeint = boost::numeric::odeint;

Eigen::Vector3d velocity_direction_body(double alpha_rad, double beta_rad) {
  return {std::cos(alpha_rad) * std::cos(beta_rad), std::sin(beta_rad), std::sin(alpha_rad) * std::cos(beta_rad)};
}

struct Euler321 {
  double phi_rad, theta_rad, psi_rad;
};

Euler321 euler_from(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  return {std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y)),
          std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0)),
          std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))};
}

TimeHistoryRow make_row(const SixDofSystem& sys, const SixDofState& x, double t_s) {
  const FlightCondition c = sys.condition(x, t_s);
  const Eigen::Quaterniond raw(x[sx::q0], x[sx::q1], x[sx::q2], x[sx::q3]);
  const Eigen::Quaterniond q = raw.normalized();
  const Euler321 e = euler_from(q);
  TimeHistoryRow r;
  r.t_s = t_s;
  r.north_m = x[sx::north_m];
  r.east_m = x[sx::east_m];
  r.altitude_m = -x[sx::down_m];
  r.velocity_m_s = c.velocity_m_s;
  r.alpha_deg = c.alpha_rad * deg_per_rad;
  r.beta_deg = c.beta_rad * deg_per_rad;
  r.phi_deg = e.phi_rad * deg_per_rad;
  r.theta_deg = e.theta_rad * deg_per_rad;
  r.psi_deg = e.psi_rad * deg_per_rad;
  r.p_rad_s = x[sx::p_rad_s];
  r.q_rad_s = x[sx::q_rad_s];
  r.r_rad_s = x[sx::r_rad_s];
  r.omega_rad_s = c.omega_wind_rad_s;
  r.omega_filtered_rad_s = x[sx::omega_filtered_rad_s];
  r.omega_b_2v = c.flow.omega_b_2v;
  r.controls = c.flow.controls;
  r.load_factor = c.load_factor;
  r.quaternion = {q.w(), q.x(), q.y(), q.z()};
  r.quaternion_norm_error = raw.norm() - 1.0;
  return r;
}

// Thrown by the monitor to end Odeint's loop where the run stops.
struct Stopped {
  StopReason reason;
};

bool finite(const SixDofState& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

// Odeint copies the system it is given; a lambda holding a reference keeps that
// copy to one pointer (SixDofSystem itself holds the schedule and the model).
auto rhs_of(const SixDofSystem& sys) {
  return [&sys](const SixDofState& x, SixDofState& dxdt, double t) { sys(x, dxdt, t); };
}

// How many whole intervals fit in the duration. integrate_const compares
// accumulated times with the end and can drop the last one (30 s / 0.05 s gave 599
// or 600 depending on rounding); a count decided once keeps the end time in.
std::size_t intervals_in(double duration_s, double interval_s) {
  return static_cast<std::size_t>(std::floor(duration_s / interval_s * (1.0 + 1e-12)));
}

// Sees every state Odeint reports, in time order: keeps every n-th as a row, tracks
// the aerodynamic envelope, and ends the run (by throwing Stopped) on divergence,
// cancellation, the ground or, when asked, the first exit from the data.
class Monitor {
 public:
  Monitor(const SimulationInputs& in, const SixDofSystem& sys, TimeHistory& h, std::size_t every)
      : in_(in), sys_(sys), h_(h), every_(every), tracker_(in.aero->envelope()) {}

  void operator()(const SixDofState& x, double t_s) {
    if (!finite(x)) {
      h_.diverged_at_s = t_s;
      throw Stopped{StopReason::diverged};
    }
    if (in_.cancel != nullptr && in_.cancel->load(std::memory_order_relaxed)) {
      last_row(x, t_s, tracker_.observe(sys_.flow(x, t_s), t_s));
      throw Stopped{StopReason::cancelled};
    }
    if (in_.ground_altitude_m && -x[sx::down_m] < *in_.ground_altitude_m) stop_at_ground(x, t_s);
    const std::uint32_t mask = tracker_.observe(sys_.flow(x, t_s), t_s);
    if (mask != 0 && in_.outside_data == OutsideData::stop) {
      last_row(x, t_s, mask);
      h_.stopped_outside = tracker_.last_exit();
      throw Stopped{StopReason::outside_data};
    }
    if (seen_++ % every_ == 0) h_.rows.push_back(row(x, t_s, mask));
    previous_ = x;
    previous_t_s_ = t_s;
  }

  [[nodiscard]] EnvelopeSummary summary() const { return tracker_.summary(); }

 private:
  // The state where the altitude crosses the ground, linear between the last step
  // above it and this one (a step is 1/120 s: well under a metre at spin speeds).
  [[noreturn]] void stop_at_ground(const SixDofState& x, double t_s) {
    const double ground = *in_.ground_altitude_m;
    const double above = -previous_[sx::down_m] - ground;
    const double below = -x[sx::down_m] - ground;
    const double f = above / (above - below);
    SixDofState at{};
    for (std::size_t k = 0; k < at.size(); ++k) at[k] = previous_[k] + f * (x[k] - previous_[k]);
    at[sx::down_m] = -ground;
    const double at_t_s = previous_t_s_ + f * (t_s - previous_t_s_);
    last_row(at, at_t_s, tracker_.observe(sys_.flow(at, at_t_s), at_t_s));
    throw Stopped{StopReason::ground};
  }

  TimeHistoryRow row(const SixDofState& x, double t_s, std::uint32_t mask) const {
    TimeHistoryRow r = make_row(sys_, x, t_s);
    r.outside_tables = mask;
    return r;
  }

  // The row a stop ends on, whatever the output interval; it takes the place of a
  // row already at that time.
  void last_row(const SixDofState& x, double t_s, std::uint32_t mask) {
    if (!h_.rows.empty() && h_.rows.back().t_s >= t_s) h_.rows.pop_back();
    h_.rows.push_back(row(x, t_s, mask));
  }

  const SimulationInputs& in_;
  const SixDofSystem& sys_;
  TimeHistory& h_;
  std::size_t every_;
  std::size_t seen_ = 0;
  EnvelopeTracker tracker_;
  SixDofState previous_{};
  double previous_t_s_ = 0.0;
};

std::size_t run_rk4(const SimulationInputs& in, const SixDofSystem& sys, SixDofState& x, Monitor& monitor) {
  const std::size_t steps = intervals_in(in.duration_s, in.step_s);
  odeint::integrate_n_steps(odeint::runge_kutta4<SixDofState>(), rhs_of(sys), x, 0.0, in.step_s, steps,
                            std::ref(monitor));
  return steps;
}

// dopri5's observer sees the dense output at given times: the checks (envelope,
// ground, cancel) run at every output and at least this often between them.
constexpr double dopri5_check_interval_s = 0.05;

// How many checks per output interval with dopri5 (rows are kept at every n-th).
std::size_t dopri5_checks_per_output(double output_interval_s) {
  return std::max<std::size_t>(1,
                               static_cast<std::size_t>(std::ceil(output_interval_s / dopri5_check_interval_s - 1e-9)));
}

std::size_t run_dopri5(const SimulationInputs& in, const SixDofSystem& sys, SixDofState& x, Monitor& monitor) {
  // Dense output: the stepper takes the steps its error control allows and the
  // observer gets the state interpolated at each check time.
  auto stepper =
      odeint::make_dense_output(in.abs_tolerance, in.rel_tolerance, odeint::runge_kutta_dopri5<SixDofState>());
  const std::size_t per_output = dopri5_checks_per_output(in.output_interval_s);
  const double check_s = in.output_interval_s / static_cast<double>(per_output);
  std::vector<double> times(intervals_in(in.duration_s, in.output_interval_s) * per_output + 1);
  for (std::size_t i = 0; i < times.size(); ++i) times[i] = static_cast<double>(i) * check_s;
  return odeint::integrate_times(stepper, rhs_of(sys), x, times.begin(), times.end(), check_s, std::ref(monitor));
}

void check(const SimulationInputs& in) {
  if (!(in.duration_s > 0.0)) throw std::invalid_argument("6-DOF: duration must be positive");
  if (!(in.step_s > 0.0)) throw std::invalid_argument("6-DOF: step must be positive");
  if (!(in.output_interval_s > 0.0)) throw std::invalid_argument("6-DOF: output interval must be positive");
  if (in.stepper == Stepper::dopri5 && !(in.abs_tolerance > 0.0 && in.rel_tolerance > 0.0)) {
    throw std::invalid_argument("6-DOF: tolerances must be positive");
  }
  if (in.ground_altitude_m && !(in.initial.altitude_m >= *in.ground_altitude_m)) {
    throw std::invalid_argument("6-DOF: the start is below the ground");
  }
}

}  // namespace

SixDofState initial_vector(const InitialState& s) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(s.psi_deg * rad_per_deg, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(s.theta_deg * rad_per_deg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(s.phi_deg * rad_per_deg, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d dir = velocity_direction_body(s.alpha_deg * rad_per_deg, s.beta_deg * rad_per_deg);
  const Eigen::Vector3d vel = s.velocity_m_s * dir;
  const Eigen::Vector3d omega(s.p_rad_s, s.q_rad_s, s.r_rad_s);
  SixDofState x{};
  x[sx::north_m] = s.north_m;
  x[sx::east_m] = s.east_m;
  x[sx::down_m] = -s.altitude_m;
  x[sx::u_m_s] = vel.x();
  x[sx::v_m_s] = vel.y();
  x[sx::w_m_s] = vel.z();
  x[sx::q0] = q.w();
  x[sx::q1] = q.x();
  x[sx::q2] = q.y();
  x[sx::q3] = q.z();
  x[sx::p_rad_s] = s.p_rad_s;
  x[sx::q_rad_s] = s.q_rad_s;
  x[sx::r_rad_s] = s.r_rad_s;
  x[sx::omega_filtered_rad_s] = s.omega_filtered_rad_s.value_or(omega.dot(dir));
  return x;
}

InitialState initial_state_on_mode(const SpinMode& mode, const ReferenceGeometry& reference, double altitude_m,
                                   double psi_deg) {
  const Eigen::Vector3d dir = velocity_direction_body(mode.alpha_deg * rad_per_deg, mode.beta_deg * rad_per_deg);
  // Any attitude that turns the body velocity direction onto NED down will do; the
  // heading is then set by ψ, a turn about the vertical that keeps V pointing down.
  const Euler321 e = euler_from(Eigen::Quaterniond::FromTwoVectors(dir, Eigen::Vector3d::UnitZ()));
  const double omega_rad_s = 2.0 * mode.velocity_m_s * mode.omega_b_2v / reference.span_m;
  InitialState s;
  s.altitude_m = altitude_m;
  s.velocity_m_s = mode.velocity_m_s;
  s.alpha_deg = mode.alpha_deg;
  s.beta_deg = mode.beta_deg;
  s.phi_deg = e.phi_rad * deg_per_rad;
  s.theta_deg = e.theta_rad * deg_per_rad;
  s.psi_deg = psi_deg;
  s.p_rad_s = omega_rad_s * dir.x();
  s.q_rad_s = omega_rad_s * dir.y();
  s.r_rad_s = omega_rad_s * dir.z();
  s.omega_filtered_rad_s = omega_rad_s;
  return s;
}

TimeHistoryRow history_row(const SixDofSystem& sys, const SixDofState& x, double t_s) { return make_row(sys, x, t_s); }

std::string_view stop_reason_name(StopReason r) {
  constexpr EnumNames<StopReason, 5> names{{{{StopReason::duration, "duration"},
                                             {StopReason::diverged, "diverged"},
                                             {StopReason::outside_data, "outside_data"},
                                             {StopReason::ground, "ground"},
                                             {StopReason::cancelled, "cancelled"}}}};
  return names.name(r);
}

TimeHistory simulate(const SimulationInputs& in) {
  check(in);
  const SixDofSystem sys(
      {in.reference, in.mass_case, in.aero, in.filter_time_constant_s, in.controls, in.fixed_density_kg_m3});
  SixDofState x = initial_vector(in.initial);
  TimeHistory h;
  h.rows.reserve(static_cast<std::size_t>(in.duration_s / in.output_interval_s) + 2);
  // Odeint observes every step; keep every n-th, n the output interval in steps.
  const std::size_t every =
      in.stepper == Stepper::rk4
          ? std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(in.output_interval_s / in.step_s)))
          : dopri5_checks_per_output(in.output_interval_s);
  Monitor monitor(in, sys, h, every);
  try {
    h.steps = in.stepper == Stepper::rk4 ? run_rk4(in, sys, x, monitor) : run_dopri5(in, sys, x, monitor);
  } catch (const Stopped& s) {
    h.stopped = s.reason;
  }
  h.envelope = monitor.summary();
  return h;
}

}  // namespace rotary::analysis

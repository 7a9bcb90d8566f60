#include "analysis/trainer/trainer_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/aircraft/units.hpp"
#include "analysis/atmosphere/atmosphere.hpp"
#include "analysis/text/enum_names.hpp"
#include "analysis/trainer/sixdof_normal_flight.hpp"
#include "analysis/trainer/trainer_equations.hpp"

namespace rotary::analysis {

static_assert(sizeof(TrainerState) <= 1024, "the trainer's state must fit in 1 KiB (issue 16)");

std::string_view trainer_phase_name(TrainerPhase p) {
  constexpr EnumNames<TrainerPhase, 5> names{{{{TrainerPhase::normal, "normal"},
                                               {TrainerPhase::gyration, "gyration"},
                                               {TrainerPhase::entry, "entry"},
                                               {TrainerPhase::developed, "developed"},
                                               {TrainerPhase::recovery, "recovery"}}}};
  return names.name(p);
}

ControlSetting surfaces_of(const PilotControls& c, const ControlGearing& g) {
  // Aft stick: trailing edge up (δe < 0); right stick: right aileron up (δa < 0);
  // right pedal: trailing edge right (δr < 0). Nose-up trim adds up elevator.
  const double trim = std::clamp(c.trim_deg, std::min(g.trim_min_deg, g.trim_max_deg), g.trim_max_deg);
  return {-g.elevator_max_deg * std::clamp(c.stick_longitudinal, -1.0, 1.0) - g.elevator_per_trim_deg * trim,
          -g.aileron_max_deg * std::clamp(c.stick_lateral, -1.0, 1.0),
          -g.rudder_max_deg * std::clamp(c.rudder, -1.0, 1.0)};
}

double aoa_units(const InstrumentScaling& k, double alpha_deg) {
  return std::clamp(k.aoa_units_offset + k.aoa_units_per_deg * alpha_deg, 0.0, k.aoa_units_max);
}

double turn_needle(const InstrumentScaling& k, double turn_rate_deg_s) {
  return std::clamp(turn_rate_deg_s / k.turn_needle_full_deg_s, -1.0, 1.0);
}

namespace {

// A control's position as a sense: beyond a third of its travel it is deflected.
constexpr double deflected = 1.0 / 3.0;

ControlSense sense_of(double x) {
  return x > deflected ? ControlSense::with_spin : x < -deflected ? ControlSense::against_spin : ControlSense::neutral;
}
StickSense stick_sense_of(double x) {
  return x > deflected ? StickSense::aft : x < -deflected ? StickSense::forward : StickSense::neutral;
}

}  // namespace

const RecoveryRule* recovery_rule(const ModeParameters& m, const PilotControls& c, double ksign) {
  const ControlSense rudder = sense_of(c.rudder * ksign);
  const ControlSense lateral = sense_of(c.stick_lateral * ksign);
  const StickSense stick = stick_sense_of(c.stick_longitudinal);
  for (const auto& r : m.recovery) {
    if ((r.rudder == ControlSense::any || r.rudder == rudder) &&
        (r.lateral == ControlSense::any || r.lateral == lateral) &&
        (r.longitudinal == StickSense::any || r.longitudinal == stick)) {
      return &r;
    }
  }
  return nullptr;
}

double tas_of_ias_m_s(double ias_kt, double altitude_m) {
  const double rho = isa(std::clamp(altitude_m, -1000.0, 20000.0)).density_kg_m3;
  return ias_kt / kt_per_m_s * std::sqrt(1.225 / rho);
}

double ias_kt_of_tas(double tas_m_s, double altitude_m) {
  const double rho = isa(std::clamp(altitude_m, -1000.0, 20000.0)).density_kg_m3;
  return tas_m_s * kt_per_m_s * std::sqrt(rho / 1.225);
}

namespace trainer_detail {

void seed_rng(TrainerState& s, std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& w : s.rng) {
    x += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = x;
    z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
    w = z ^ (z >> 31U);
  }
}

double uniform01(TrainerState& s) {
  auto& r = s.rng;
  const auto rotl = [](std::uint64_t v, unsigned k) { return (v << k) | (v >> (64U - k)); };
  const std::uint64_t result = rotl(r[1] * 5U, 7U) * 9U;
  const std::uint64_t t = r[1] << 17U;
  r[2] ^= r[0];
  r[3] ^= r[1];
  r[1] ^= r[2];
  r[0] ^= r[3];
  r[2] ^= t;
  r[3] = rotl(r[3], 45U);
  return static_cast<double>(result >> 11U) * 0x1.0p-53;
}

double sine(double t, double t_ref, double period_s) { return std::sin(two_pi * (t - t_ref) / period_s); }

double smoothstep(double x) {
  const double c = std::clamp(x, 0.0, 1.0);
  return c * c * (3.0 - 2.0 * c);
}

double wrap_deg(double a) { return -std::remainder(-a, 360.0); }

const ModeParameters& mode_of(const TrainerContext& ctx, const TrainerState& s) {
  const ModeParameters* m = ctx.parameters->mode(s.mode);
  if (m == nullptr) throw std::logic_error("trainer: a phase of a mode the parameters do not have");
  return *m;
}

void advance_displayed(TrainerState& s, double dphi_deg, double descent_m_s, double dt) {
  const double dpsi = (s.turn_rate_deg_s + dphi_deg / dt * std::sin(s.theta_deg * rad_per_deg)) * dt;
  s.psi_deg = wrap_deg(s.psi_deg + dpsi);
  s.altitude_m -= descent_m_s * dt;
  const double gamma = std::clamp(s.theta_deg - s.alpha_deg, -90.0, 90.0) * rad_per_deg;
  s.north_m += s.tas_m_s * std::cos(gamma) * std::cos(s.psi_deg * rad_per_deg) * dt;
  s.east_m += s.tas_m_s * std::cos(gamma) * std::sin(s.psi_deg * rad_per_deg) * dt;
  // In a steady descent the aerodynamic force balances the weight: a z accelerometer
  // reads the weight's body-z component.
  s.load_factor = std::cos(s.theta_deg * rad_per_deg) * std::cos(s.phi_deg * rad_per_deg);
}

}  // namespace trainer_detail

namespace {

using namespace trainer_detail;

void draw_flight(TrainerState& s) {
  auto& d = s.draws;
  for (double* v :
       {&d.roll_s,           &d.entry_s,       &d.entry_turns, &d.pitch_up,       &d.pitch_down,   &d.incipient_amp,
        &d.seconds_per_turn, &d.turn_rate_amp, &d.theta_mean,  &d.theta_amp,      &d.theta_period, &d.alpha_mean,
        &d.alpha_amp,        &d.alpha_period,  &d.ias_mean,    &d.ias_amp,        &d.ias_period,   &d.ias_tau,
        &d.height_per_turn,  &d.phi_period,    &d.phi_amp,     &d.recovery_turns, &d.final_stage,  &d.recovery_theta,
        &d.recovery_alpha,   &d.recovery_ias,  &d.gyration_s,  &d.gyration_amp,   &d.mode_choice}) {
    *v = uniform01(s);
  }
}

// Table A1: the mode a loading spins in (erect spin or diving spiral).
SpinModeKind mode_for_loading(const TrainerParameters& p, const TrainerLoading& l, double u01) {
  if (!p.erect_spin) return SpinModeKind::diving_spiral;
  if (!p.diving_spiral) return SpinModeKind::erect_spin;
  if (p.loading.erect_needs_tanks && !l.tanks) return SpinModeKind::diving_spiral;
  const double fuel = std::clamp(l.external_fuel_lb, 0.0, p.external_fuel_max_lb);
  if (fuel > p.loading.classic_min_external_fuel_lb) return SpinModeKind::erect_spin;
  if (fuel <= 0.0) return SpinModeKind::diving_spiral;
  return u01 < fuel / p.loading.classic_min_external_fuel_lb ? SpinModeKind::erect_spin : SpinModeKind::diving_spiral;
}

// The departure (seed 001 Appendix: pro-spin controls at 20–21 units AOA).
void check_departure(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double now_s) {
  const TrainerParameters& p = *ctx.parameters;
  const EntryRule& e = p.entry;
  if (aoa_units(p.instruments, s.alpha_deg) < e.aoa_units) return;
  const bool rudder = std::abs(c.rudder) >= e.min_rudder && c.stick_longitudinal >= e.min_aft_stick;
  const bool aileron = !rudder && std::abs(c.stick_lateral) >= e.aileron_entry && p.diving_spiral.has_value();
  if (!rudder && !aileron) return;
  const double ksign = rudder ? (c.rudder > 0.0 ? 1.0 : -1.0) : (c.stick_lateral > 0.0 ? 1.0 : -1.0);
  const SpinModeKind mode =
      aileron ? SpinModeKind::diving_spiral : mode_for_loading(p, ctx.loading, s.draws.mode_choice);
  // Table A2 item 4: a nose-down trim gives post-stall gyrations, no erect spin; the
  // diving spiral's entries are "TRIM: any" (Table A3).
  if (mode == SpinModeKind::erect_spin && c.trim_deg < e.min_trim_deg) {
    begin_gyration(ctx, s, ksign, now_s);
    return;
  }
  begin_entry(ctx, s, mode, ksign, now_s);
}

double total_mass_kg(const TrainerParameters& p, const TrainerLoading& l) {
  constexpr double kg_per_lb = 0.45359237;
  const double external =
      l.tanks ? 2.0 * p.tank_empty_mass_lb + std::clamp(l.external_fuel_lb, 0.0, p.external_fuel_max_lb) : 0.0;
  return p.mass_case.mass_kg + external * kg_per_lb;
}

JetFlightInputs jet_inputs(const TrainerContext& ctx) {
  const TrainerParameters& p = *ctx.parameters;
  return {&p.jet, p.reference, total_mass_kg(p, ctx.loading), p.mass_case.iyy_kg_m2};
}

void show_jet(const TrainerContext& ctx, TrainerState& s, double de_deg) {
  const JetFlightState& j = s.jet;
  s.alpha_deg = j.alpha_rad * deg_per_rad;
  s.beta_deg = 0.0;
  s.phi_deg = wrap_deg(j.phi_rad * deg_per_rad);
  s.theta_deg = (j.gamma_rad + j.alpha_rad * std::cos(j.phi_rad)) * deg_per_rad;
  s.psi_deg = wrap_deg(j.psi_rad * deg_per_rad);
  s.tas_m_s = j.v_m_s;
  s.altitude_m = j.altitude_m;
  s.north_m = j.north_m;
  s.east_m = j.east_m;
  s.load_factor = jet_forces(jet_inputs(ctx), j, de_deg).load_factor;
}

}  // namespace

namespace trainer_detail {

void step_normal(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt) {
  const ControlSetting surfaces = surfaces_of(c, ctx.parameters->gearing);
  if (ctx.parameters->normal_flight == NormalFlightKind::sixdof && ctx.sixdof != nullptr) {
    ctx.sixdof->step(s, surfaces, dt);
  } else {
    step_jet(jet_inputs(ctx), s.jet, surfaces.de_deg, c.stick_lateral, dt);
    show_jet(ctx, s, surfaces.de_deg);
  }
  s.turn_rate_deg_s = 0.0;  // set from the body rates by step_trainer
  s.ias_kt = ias_kt_of_tas(s.tas_m_s, s.altitude_m);
  check_departure(ctx, s, c, s.t_s + dt);
}

void resume_normal_flight(const TrainerContext& ctx, TrainerState& s) {
  s.phase = TrainerPhase::normal;
  s.uncovered_controls = false;  // in normal flight every combination is the aerodynamic model's
  s.recovery_stage = 0;
  if (ctx.parameters->normal_flight == NormalFlightKind::sixdof && ctx.sixdof != nullptr) {
    ctx.sixdof->resume(s);
    return;
  }
  JetFlightState& j = s.jet;
  j.v_m_s = s.tas_m_s;
  j.alpha_rad = s.alpha_deg * rad_per_deg;
  j.phi_rad = s.phi_deg * rad_per_deg;
  j.gamma_rad = std::clamp(s.theta_deg - s.alpha_deg, -89.0, 89.0) * rad_per_deg;
  j.q_rad_s = 0.0;
  j.p_rad_s = 0.0;
  j.psi_rad = s.psi_deg * rad_per_deg;
  j.altitude_m = s.altitude_m;
  j.north_m = s.north_m;
  j.east_m = s.east_m;
}

}  // namespace trainer_detail

namespace {

// The rate about the earth's vertical of a state's body rates (°/s).
double vertical_rate_deg_s(const TrainerState& s) {
  const double ph = s.phi_deg * rad_per_deg, th = s.theta_deg * rad_per_deg;
  return (-std::sin(th) * s.p_rad_s + std::sin(ph) * std::cos(th) * s.q_rad_s +
          std::cos(ph) * std::cos(th) * s.r_rad_s) *
         deg_per_rad;
}

}  // namespace

TrainerState start_trainer(const TrainerContext& ctx, const TrainerStart& start, std::uint64_t seed) {
  const TrainerParameters& p = *ctx.parameters;
  TrainerState s;
  seed_rng(s, seed);
  draw_flight(s);
  if (p.normal_flight == NormalFlightKind::sixdof && ctx.sixdof == nullptr) {
    throw std::invalid_argument("this trainer flies normal flight on its aircraft's 6-DOF, and none was given");
  }
  const double altitude = start.altitude_ft * m_per_ft;
  const double tas = tas_of_ias_m_s(start.ias_kt, altitude);
  double de = 0.0;
  if (p.normal_flight == NormalFlightKind::sixdof && ctx.sixdof != nullptr) {
    if (!ctx.sixdof->start(s, tas, altitude, start.psi_deg, de)) {
      throw std::invalid_argument("the aircraft's 6-DOF has no wings-level glide at " + std::to_string(start.ias_kt) +
                                  " KIAS");
    }
  } else {
    double alpha = 0.0;
    if (!trim_jet_level(jet_inputs(ctx), tas, altitude, alpha, de)) {
      throw std::invalid_argument("no 1 g level flight at " + std::to_string(start.ias_kt) +
                                  " KIAS: below the stall speed");
    }
    s.jet = {tas, 0.0, alpha * rad_per_deg, 0.0, 0.0, 0.0, start.psi_deg * rad_per_deg, altitude, 0.0, 0.0};
    show_jet(ctx, s, de);
  }
  s.ias_kt = ias_kt_of_tas(s.tas_m_s, s.altitude_m);
  s.trim_stick = -(de + p.gearing.elevator_per_trim_deg * start.trim_deg) / p.gearing.elevator_max_deg;
  return s;
}

void shift_trainer_time(TrainerState& s, double delta_s) {
  for (double* t : {&s.t_s, &s.t0_s, &s.t_star_s, &s.t_dev_s, &s.t_prime_s, &s.gyration_end_s}) *t += delta_s;
}

void step_trainer_hosted(const TrainerContext& ctx, TrainerState& s, const PilotControls& c,
                         const HostFlightState& host, double dt_s) {
  if (s.phase != TrainerPhase::normal) {
    step_trainer(ctx, s, c, dt_s);
    return;
  }
  if (!(dt_s > 0.0 && dt_s <= 0.1)) throw std::invalid_argument("trainer frame time must be in (0, 0.1] s");
  s.north_m = host.north_m;
  s.east_m = host.east_m;
  s.altitude_m = host.altitude_m;
  s.tas_m_s = host.tas_m_s;
  s.alpha_deg = host.alpha_deg;
  s.beta_deg = host.beta_deg;
  s.phi_deg = wrap_deg(host.phi_deg);
  s.theta_deg = host.theta_deg;
  s.psi_deg = wrap_deg(host.psi_deg);
  s.p_rad_s = host.p_rad_s;
  s.q_rad_s = host.q_rad_s;
  s.r_rad_s = host.r_rad_s;
  s.load_factor = host.load_factor;
  s.ias_kt = ias_kt_of_tas(s.tas_m_s, s.altitude_m);
  s.turn_rate_deg_s = vertical_rate_deg_s(s);
  check_departure(ctx, s, c, s.t_s + dt_s);
  s.t_s += dt_s;
}

void step_trainer(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt_s) {
  if (!(dt_s > 0.0 && dt_s <= 0.1)) throw std::invalid_argument("trainer frame time must be in (0, 0.1] s");
  const double phi0 = s.phi_deg, theta0 = s.theta_deg, psi0 = s.psi_deg;
  switch (s.phase) {
    case TrainerPhase::normal:
      step_normal(ctx, s, c, dt_s);
      break;
    case TrainerPhase::gyration:
      step_gyration(ctx, s, dt_s);
      break;
    case TrainerPhase::entry:
      step_entry(ctx, s, c, dt_s);
      break;
    case TrainerPhase::developed:
      step_developed(ctx, s, c, dt_s);
      break;
    case TrainerPhase::recovery:
      step_recovery(ctx, s, c, dt_s);
      break;
  }
  s.t_s += dt_s;
  // Body rates from the frame's Euler rates, for the history (the metrics count turns
  // from them): p = φ̇ − ψ̇ sin θ, q = θ̇ cos φ + ψ̇ cos θ sin φ, r = −θ̇ sin φ + ψ̇ cos θ cos φ.
  const double phid = wrap_deg(s.phi_deg - phi0) / dt_s * rad_per_deg;
  const double thetad = (s.theta_deg - theta0) / dt_s * rad_per_deg;
  const double psid = wrap_deg(s.psi_deg - psi0) / dt_s * rad_per_deg;
  const double ph = s.phi_deg * rad_per_deg, th = s.theta_deg * rad_per_deg;
  s.p_rad_s = phid - psid * std::sin(th);
  s.q_rad_s = thetad * std::cos(ph) + psid * std::cos(th) * std::sin(ph);
  s.r_rad_s = -thetad * std::sin(ph) + psid * std::cos(th) * std::cos(ph);
  if (s.phase == TrainerPhase::normal) s.turn_rate_deg_s = (psid - phid * std::sin(th)) * deg_per_rad;
}

}  // namespace rotary::analysis

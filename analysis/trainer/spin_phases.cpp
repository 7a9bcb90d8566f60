// The phase equations of the spin (seed 001, "Simulation Method"; issue 16). Roll
// angle as the paper gives it (Eqs. 1–10); the other variables "modelled in a
// similar fashion", each with its equation here. Notation: t_{i+1} = t + Δt (tn),
// ksign = ±1 the spin's side, u the flight's random draws (trainer_model.hpp).
#include <algorithm>
#include <cmath>

#include "analysis/aircraft/units.hpp"
#include "analysis/trainer/trainer_equations.hpp"

namespace rotary::analysis::trainer_detail {
namespace {

// x_a,i+1 = x_a,i + (x_ac − x_a,i)·Δt/T: an amplitude (or mean) reaching its target
// exponentially with time constant T (Eq. 4's form).
void approach(double& x, double target, double dt, double tau_s) { x += (target - x) * std::min(1.0, dt / tau_s); }

struct Periods {
  double phi, theta, alpha, ias;
};

Periods periods(const ModeParameters& m, const FlightDraws& d) {
  return {m.phi_period_s.at(d.phi_period), m.theta_deg.period_s.at(d.theta_period),
          m.alpha_deg.period_s.at(d.alpha_period), m.ias_kt.period_s.at(d.ias_period)};
}

// θ, α and IAS after the roll, in the developed spin and (with their means moved)
// in the recovery: x = x̄ + x_a·sin(2π(t_{i+1} − t*)/T_x), x_a per Eq. 4's form and
// x̄ lagged to its target with the airspeed's time constant (2 s for the angles).
void oscillate_attitude(TrainerState& s, const ModeParameters& m, double tn, double dt, double scale) {
  const FlightDraws& d = s.draws;
  const Periods T = periods(m, d);
  approach(s.theta_amp_deg, m.theta_deg.amplitude.at(d.theta_amp), dt, T.theta);
  approach(s.alpha_amp_deg, m.alpha_deg.amplitude.at(d.alpha_amp), dt, T.alpha);
  approach(s.ias_amp_kt, m.ias_kt.amplitude.at(d.ias_amp), dt, T.ias);
  s.theta_deg = s.theta_mean_deg + scale * s.theta_amp_deg * sine(tn, s.t_star_s, T.theta);
  // α leads θ by a quarter period: the nose pitches down as the wing's α peaks.
  s.alpha_deg = s.alpha_mean_deg + scale * s.alpha_amp_deg * sine(tn + 0.25 * T.alpha, s.t_star_s, T.alpha);
  s.ias_kt = std::max(0.0, s.ias_mean_kt + scale * s.ias_amp_kt * sine(tn, s.t_star_s, T.ias));
  s.tas_m_s = tas_of_ias_m_s(s.ias_kt, s.altitude_m);
}

// The spin's descent: the table's height loss per turn at the turn rate.
double spin_descent_m_s(const ModeParameters& m, const TrainerState& s, double rate_deg_s) {
  return m.height_loss_per_turn_ft.at(s.draws.height_per_turn) * m_per_ft * std::abs(rate_deg_s) / 360.0;
}

// The recovery rule's verdict on the controls of this frame: recovers, or the spin
// goes on (pro-spin controls, or a combination the parameters do not cover).
const RecoveryRule* recovering(const ModeParameters& m, TrainerState& s, const PilotControls& c) {
  const RecoveryRule* r = recovery_rule(m, c, s.ksign);
  s.uncovered_controls = r == nullptr || r->effect == RecoveryEffect::not_covered;
  return r != nullptr && r->effect == RecoveryEffect::recovers ? r : nullptr;
}

// Table A2 item 1's pitch during the roll: up to the pitch-up at a quarter of the
// roll, down to the pitch-down after half of it (180° of roll), back to the spin's
// mean by its end; smoothstep between the keyframes.
double roll_pitch_deg(const TrainerState& s, const ModeParameters& m, double rho) {
  const double up = m.entry_pitch_up_deg.at(s.draws.pitch_up);
  const double down = m.entry_pitch_down_deg.at(s.draws.pitch_down);
  const double mean = m.theta_deg.mean.at(s.draws.theta_mean);
  if (rho < 0.25) return s.theta0_deg + (up - s.theta0_deg) * smoothstep(rho / 0.25);
  if (rho < 0.5) return up + (down - up) * smoothstep((rho - 0.25) / 0.25);
  return down + (mean - down) * smoothstep((rho - 0.5) / 0.5);
}

}  // namespace

void begin_entry(const TrainerContext& ctx, TrainerState& s, SpinModeKind mode, double ksign, double now_s) {
  s.phase = TrainerPhase::entry;
  s.mode = mode;
  s.ksign = ksign;
  const ModeParameters& m = mode_of(ctx, s);
  const FlightDraws& d = s.draws;
  const double roll = m.roll_s.at(d.roll_s);
  s.t0_s = now_s;
  s.t_star_s = s.t0_s + roll;
  s.t_dev_s = s.t0_s + std::max(m.entry_s.at(d.entry_s), roll + 1.0);
  s.phi0_deg = s.phi_deg;
  s.roll_angle_deg = s.phi_deg;
  s.theta0_deg = s.theta_deg;
  s.alpha0_deg = s.alpha_deg;
  s.ias0_kt = s.ias_kt;
  s.spin_rate_deg_s = 360.0 / m.seconds_per_turn.at(d.seconds_per_turn);
  s.mean_rate_deg_s = 0.0;
  s.phi_amp_deg = s.theta_amp_deg = s.alpha_amp_deg = s.ias_amp_kt = 0.0;
  s.theta_mean_deg = m.theta_deg.mean.at(d.theta_mean);
  s.alpha_mean_deg = m.alpha_deg.mean.at(d.alpha_mean);
  s.ias_mean_kt = s.ias_kt;
}

void step_entry(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt) {
  const ModeParameters& m = mode_of(ctx, s);
  const FlightDraws& d = s.draws;
  const double tn = s.t_s + dt;
  const double phi_before = s.phi_deg;
  // Turn rate: ω = ksign·ω_dev·f(σ), σ = (t − t0)/T_e, f = g·σ^k rising in the last
  // second to 1 by a smoothstep, with k such that the entry turns N_e times
  // (g/(k + 1) + (1 − g)·δ/2 = N_e·360/(ω_dev·T_e), δ = 1 s/T_e). g = 0.72 keeps the
  // entry's last turn over a quarter slower than the developed spin's, so that the
  // spin is developed, by the metrics' rule, where the entry ends.
  const double te = s.t_dev_s - s.t0_s;
  const double delta = std::min(0.5, 1.0 / te);
  const double mean = m.entry_turns.at(d.entry_turns) * 360.0 / (s.spin_rate_deg_s * te);
  // An entry that turns nearly as fast as the spin (mean above g/1.1) needs a higher g.
  const double g = std::clamp(1.1 * mean, 0.72, 0.95);
  const double k = std::clamp(g / std::max(1e-3, mean - (1.0 - g) * delta / 2.0) - 1.0, 0.1, 10.0);
  const double sigma = std::clamp((tn - s.t0_s) / te, 0.0, 1.0);
  const double base = g * std::pow(sigma, k);
  s.mean_rate_deg_s = s.spin_rate_deg_s * (base + (1.0 - base) * smoothstep((sigma - (1.0 - delta)) / delta));
  s.turn_rate_deg_s = s.ksign * s.mean_rate_deg_s;
  const double rho = (tn - s.t0_s) / (s.t_star_s - s.t0_s);
  if (rho <= 1.0) {
    // Eqs. 1–2: φ_{i+1} = φ_i + φ̇Δt, φ̇ = (360·ksign − φ0)/(t* − t0).
    s.roll_angle_deg += (360.0 * s.ksign - s.phi0_deg) / (s.t_star_s - s.t0_s) * dt;
    s.phi_deg = wrap_deg(s.roll_angle_deg);
    s.phi_amp_deg = std::abs(s.phi_deg);  // φ_a is initialised at t* to the roll angle there
    s.theta_deg = roll_pitch_deg(s, m, rho);
    s.alpha_deg = s.alpha0_deg + (s.alpha_mean_deg - s.alpha0_deg) * smoothstep(rho);
    approach(s.ias_mean_kt, m.ias_kt.mean.at(d.ias_mean), dt, m.ias_time_constant_s.at(d.ias_tau));
    s.ias_kt = s.ias_mean_kt;
    s.tas_m_s = tas_of_ias_m_s(s.ias_kt, s.altitude_m);
  } else {
    // Eqs. 3–4: φ_{i+1} = φ_a,i+1·sin(2π(t_{i+1} − t*)/T_φ)·ksign, φ_a → φ_ac: the
    // incipient amplitude, then, from 30 % of the way from t* to the developed spin, the
    // developed one (Table A2 items 1–2: ±60° after the first roll, under ±20° once
    // developed), so that the spin is developed in its roll as well when it is in turns.
    const double t_phi = m.phi_period_s.at(d.phi_period);
    const bool late = tn > s.t_star_s + 0.3 * (s.t_dev_s - s.t_star_s);
    approach(s.phi_amp_deg,
             late ? m.phi_amplitude_deg.at(d.phi_amp) : m.incipient_phi_amplitude_deg.at(d.incipient_amp), dt, t_phi);
    s.phi_deg = s.phi_amp_deg * sine(tn, s.t_star_s, t_phi) * s.ksign;
    approach(s.ias_mean_kt, m.ias_kt.mean.at(d.ias_mean), dt, m.ias_time_constant_s.at(d.ias_tau));
    oscillate_attitude(s, m, tn, dt, 1.0);
  }
  advance_displayed(s, wrap_deg(s.phi_deg - phi_before), spin_descent_m_s(m, s, s.mean_rate_deg_s), dt);
  if (const RecoveryRule* r = recovering(m, s, c)) {
    begin_recovery(ctx, s, *r, tn);
  } else if (tn >= s.t_dev_s) {
    s.phase = TrainerPhase::developed;
  }
}

void step_developed(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt) {
  const ModeParameters& m = mode_of(ctx, s);
  const FlightDraws& d = s.draws;
  const double tn = s.t_s + dt;
  const double phi_before = s.phi_deg;
  const ControlSetting surf = surfaces_of(c, ctx.parameters->gearing);
  const bool forward = surf.de_deg > m.forward_elevator_deg;
  const double t_phi = m.phi_period_s.at(d.phi_period);
  // ω = ksign·(ω̄ + ω_a·sin(2π(t − t*)/T_φ)); ω̄ → ω_dev (+ the forward elevator's
  // increase, Table A2 item 9) with a 2 s time constant.
  approach(s.mean_rate_deg_s, s.spin_rate_deg_s + (forward ? m.forward_turn_rate_increase_deg_s : 0.0), dt, 2.0);
  s.turn_rate_deg_s =
      s.ksign * (s.mean_rate_deg_s + m.turn_rate_amplitude_deg_s.at(d.turn_rate_amp) * sine(tn, s.t_star_s, t_phi));
  // Eq. 6: φ'_ac = 3|δa| above a third of δa_max, else 20 (this flight's draw);
  // φ''_ac = Δφ with δe > a₁; a spiral's amplitude grows with airspeed.
  const double da = std::abs(surf.da_deg);
  double target = da > ctx.parameters->gearing.aileron_max_deg / 3.0 ? m.phi_amplitude_per_aileron * da
                                                                     : m.phi_amplitude_deg.at(d.phi_amp);
  target += forward ? m.forward_phi_increase_deg : 0.0;
  target += m.phi_amplitude_per_kt * std::max(0.0, s.ias_mean_kt - m.ias_kt.mean.lo);
  // Eq. 5: φ_{i+1} = φ_a,i+1·sin(2π(t_{i+1} − t*)/T_φ)·ksign, φ_a by Eq. 6's lag.
  approach(s.phi_amp_deg, std::min(target, m.phi_amplitude_max_deg), dt, t_phi);
  s.phi_deg = s.phi_amp_deg * sine(tn, s.t_star_s, t_phi) * s.ksign;
  approach(s.theta_mean_deg, m.theta_deg.mean.at(d.theta_mean), dt, 2.0);
  approach(s.alpha_mean_deg, m.alpha_deg.mean.at(d.alpha_mean), dt, 2.0);
  approach(s.ias_mean_kt, m.ias_kt.mean.at(d.ias_mean), dt, m.ias_time_constant_s.at(d.ias_tau));
  oscillate_attitude(s, m, tn, dt, 1.0);
  advance_displayed(s, wrap_deg(s.phi_deg - phi_before), spin_descent_m_s(m, s, s.mean_rate_deg_s), dt);
  if (const RecoveryRule* r = recovering(m, s, c)) begin_recovery(ctx, s, *r, tn);
}

void begin_gyration(const TrainerContext& ctx, TrainerState& s, double ksign, double now_s) {
  const EntryRule& e = ctx.parameters->entry;
  s.phase = TrainerPhase::gyration;
  s.ksign = ksign;
  s.t0_s = now_s;
  s.gyration_end_s = now_s + e.gyration_s.at(s.draws.gyration_s);
  s.phi0_deg = s.phi_deg;
  s.theta0_deg = s.theta_deg;
  s.alpha0_deg = s.alpha_deg;
}

// A post-stall gyration (Table A2 item 4: no spin): under an envelope
// e = sin(π(t − t0)/T_g), φ = φ0 + ksign·A·e·sin(2π(t − t0)/2.5 s), the nose drops
// 25°·e, α rises 8°·e, and the turn rate wobbles about zero (15°/s·e·sin(2π(t − t0)/3 s)).
void step_gyration(const TrainerContext& ctx, TrainerState& s, double dt) {
  const EntryRule& e = ctx.parameters->entry;
  const double tn = s.t_s + dt;
  const double span = s.gyration_end_s - s.t0_s;
  const double env = std::sin(std::numbers::pi * std::clamp((tn - s.t0_s) / span, 0.0, 1.0));
  const double phi_before = s.phi_deg;
  s.phi_deg = wrap_deg(s.phi0_deg +
                       s.ksign * e.gyration_phi_amplitude_deg.at(s.draws.gyration_amp) * env * sine(tn, s.t0_s, 2.5));
  s.theta_deg = s.theta0_deg - 25.0 * env;
  s.alpha_deg = s.alpha0_deg + 8.0 * env;
  s.turn_rate_deg_s = s.ksign * 15.0 * env * sine(tn, s.t0_s, 3.0);
  s.ias_kt = ias_kt_of_tas(s.tas_m_s, s.altitude_m);
  const double descent = std::max(0.0, -s.tas_m_s * std::sin((s.theta_deg - s.alpha_deg) * rad_per_deg));
  advance_displayed(s, wrap_deg(s.phi_deg - phi_before), descent, dt);
  if (tn >= s.gyration_end_s) resume_normal_flight(ctx, s);
}

}  // namespace rotary::analysis::trainer_detail

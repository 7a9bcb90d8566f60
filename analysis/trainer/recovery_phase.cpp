// Recovery from the spin (seed 001 Eqs. 7–10; issue 16): two stages, above and below
// the stage rate (40°/s, "the turn rate rapidly goes to zero in the last one-quarter
// turn"), the first's pace set by the applied controls' turns N against the optimum
// ones' N_opt, the second lasting T_f. Controls that stop recovering (premature
// removal) revert to the spin.
#include <algorithm>
#include <cmath>

#include "analysis/aircraft/units.hpp"
#include "analysis/trainer/trainer_equations.hpp"

namespace rotary::analysis::trainer_detail {
namespace {

// The turn rate under which a recovery is complete whatever the controls (the
// scripted pilot's "turn stopped" cue as well).
constexpr double stopped_rate_deg_s = 5.0;

// Turns in the second stage: the rate falls linearly from the stage rate to zero in T_f.
double final_stage_turns(const ModeParameters& m, double t_f) { return m.stage_rate_deg_s * t_f / 720.0; }

double turns_of(const RecoveryRule& r, const FlightDraws& d) { return r.turns ? r.turns->at(d.recovery_turns) : 0.0; }

// N_opt: the fewest turns any recovering combination of the parameters takes (this
// flight's draw of each range).
double optimum_turns(const ModeParameters& m, const FlightDraws& d, const RecoveryRule& applied) {
  double best = turns_of(applied, d);
  for (const auto& r : m.recovery) {
    if (r.effect == RecoveryEffect::recovers && r.turns) best = std::min(best, turns_of(r, d));
  }
  return best;
}

// The recovery's means: θ, α and IAS move from where the recovery began to the
// recovery's targets as the turn rate falls, x̄ = x_from + (x_rec − x_from)·S(r),
// r = 1 − |ω|/|ω_start| (S the smoothstep).
void recovery_attitude(TrainerState& s, const ModeParameters& m, double tn, double r) {
  const FlightDraws& d = s.draws;
  const double S = smoothstep(r);
  s.theta_mean_deg = s.recovery_from_deg + (m.recovery_theta_deg.at(d.recovery_theta) - s.recovery_from_deg) * S;
  s.alpha_mean_deg =
      s.recovery_alpha_from_deg + (m.recovery_alpha_deg.at(d.recovery_alpha) - s.recovery_alpha_from_deg) * S;
  s.ias_mean_kt = s.recovery_ias_from_kt + (m.recovery_ias_kt.at(d.recovery_ias) - s.recovery_ias_from_kt) * S;
  const double fade = 1.0 - r;
  s.theta_deg =
      s.theta_mean_deg + fade * s.theta_amp_deg * sine(tn, s.t_star_s, m.theta_deg.period_s.at(d.theta_period));
  const double t_alpha = m.alpha_deg.period_s.at(d.alpha_period);
  s.alpha_deg =
      s.alpha_mean_deg + fade * s.alpha_amp_deg * sine(tn + 0.25 * t_alpha, s.t_star_s, t_alpha);  // the spin's lead
  s.ias_kt =
      std::max(0.0, s.ias_mean_kt + fade * s.ias_amp_kt * sine(tn, s.t_star_s, m.ias_kt.period_s.at(d.ias_period)));
  s.tas_m_s = tas_of_ias_m_s(s.ias_kt, s.altitude_m);
}

// Stage 1 (|ω| above the stage rate), Eq. 7 with Δt' = Δt·(N_opt − n_f)/(N − n_f):
// the paper's Δt·N_opt/N with the final stage's n_f turns taken out of both, so that
// the combination's recovery takes exactly its N turns (the paper's form gives
// N − n_f·(N/N_opt − 1)). |ω| falls (ω0 − ω_s)·Δt'/T_r a frame.
void stage_one(TrainerState& s, const ModeParameters& m, double n, double dt, double tn) {
  const double n_f = final_stage_turns(m, s.t_f_s);
  const double dt_prime = dt * std::max(0.01, s.n_opt - n_f) / std::max(0.01, n - n_f);
  const double span = std::max(1e-6, s.recovery_rate0_deg_s - m.stage_rate_deg_s);
  s.mean_rate_deg_s -= span * dt_prime / s.t_r_s;
  const double t_r_left = s.t_r_s * std::max(0.0, s.mean_rate_deg_s - m.stage_rate_deg_s) / span;
  s.phi_amp_deg -= s.phi_amp_deg * dt_prime / (t_r_left + s.t_f_s);  // Eq. 7
  if (s.mean_rate_deg_s <= m.stage_rate_deg_s) {
    s.recovery_stage = 2;
    s.t_prime_s = tn;
    s.stage2_rate0_deg_s = s.mean_rate_deg_s;
  }
}

// Stage 2, Eq. 10: φ_a,i+1 = φ_a,i − φ_a,i·Δt/(T_f − t + t'), the rate falling to zero
// at t' + T_f (a rule in seconds, a diving spiral's: at t' + its seconds).
void stage_two(TrainerState& s, const RecoveryRule& rule, double dt, double tn) {
  const double t_f = rule.seconds ? rule.seconds->at(s.draws.recovery_turns) : s.t_f_s;
  const double left = t_f - (tn - dt - s.t_prime_s);
  s.mean_rate_deg_s = left > dt ? s.mean_rate_deg_s * (1.0 - dt / left) : 0.0;
  s.phi_amp_deg = left > dt ? s.phi_amp_deg - s.phi_amp_deg * dt / left : 0.0;
}

}  // namespace

void begin_recovery(const TrainerContext& ctx, TrainerState& s, const RecoveryRule& rule, double now_s) {
  const ModeParameters& m = mode_of(ctx, s);
  const FlightDraws& d = s.draws;
  s.phase = TrainerPhase::recovery;
  s.last_rule = static_cast<std::uint8_t>(&rule - m.recovery.data());
  s.recovery_rate0_deg_s = std::max(1e-3, s.mean_rate_deg_s);
  s.t_f_s = m.final_stage_s.at(d.final_stage);
  s.n_opt = optimum_turns(m, d, rule);
  // T_r: the time to the stage rate had the optimum recovery been applied now, the
  // rate falling linearly: N_opt − n_f = (ω0 + ω_s)/2·T_r/360.
  const double n_f = final_stage_turns(m, s.t_f_s);
  s.t_r_s = std::max(0.2, 720.0 * std::max(0.01, s.n_opt - n_f) / (s.recovery_rate0_deg_s + m.stage_rate_deg_s));
  const bool above = s.mean_rate_deg_s > m.stage_rate_deg_s && !rule.seconds;
  s.recovery_stage = above ? 1 : 2;
  if (!above) {
    s.t_prime_s = now_s;
    s.stage2_rate0_deg_s = s.mean_rate_deg_s;
  }
  s.recovery_from_deg = s.theta_mean_deg;
  s.recovery_alpha_from_deg = s.alpha_mean_deg;
  s.recovery_ias_from_kt = s.ias_mean_kt;
}

void step_recovery(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt) {
  const ModeParameters& m = mode_of(ctx, s);
  const RecoveryRule* rule = recovery_rule(m, c, s.ksign);
  const bool recovering = rule != nullptr && rule->effect == RecoveryEffect::recovers;
  // Below the stopped rate the controls no longer matter: nothing is uncovered.
  s.uncovered_controls =
      s.mean_rate_deg_s > stopped_rate_deg_s && (rule == nullptr || rule->effect == RecoveryEffect::not_covered);
  if (!recovering && s.mean_rate_deg_s > stopped_rate_deg_s) {
    // Premature removal of the recovery controls: back to the spin, whose equations
    // bring the turn rate, θ, α and the airspeed back to it smoothly.
    s.phase = TrainerPhase::developed;
    s.recovery_stage = 0;
    step_developed(ctx, s, c, dt);
    return;
  }
  // Below the stopped rate the turn ends whatever the controls (the needle is
  // centred: neutralising the lateral stick then, as Table A2 item 3 asks, is not
  // premature), at the pace of the last recovering combination.
  if (recovering) s.last_rule = static_cast<std::uint8_t>(rule - m.recovery.data());
  rule = &m.recovery.at(s.last_rule);
  const double tn = s.t_s + dt;
  const double phi_before = s.phi_deg;
  if (s.recovery_stage == 1) {
    stage_one(s, m, turns_of(*rule, s.draws), dt, tn);
  } else {
    stage_two(s, *rule, dt, tn);
  }
  s.turn_rate_deg_s = s.ksign * s.mean_rate_deg_s;
  s.phi_deg = s.phi_amp_deg * sine(tn, s.t_star_s, m.phi_period_s.at(s.draws.phi_period)) * s.ksign;  // Eqs. 8, 9
  const double r = std::clamp(1.0 - s.mean_rate_deg_s / s.recovery_rate0_deg_s, 0.0, 1.0);
  recovery_attitude(s, m, tn, r);
  // The descent passes from the spin's (height per turn) to the dive's (V sin γ, γ = θ − α).
  const double spin = m.height_loss_per_turn_ft.at(s.draws.height_per_turn) * m_per_ft * s.mean_rate_deg_s / 360.0;
  const double dive = std::max(0.0, -s.tas_m_s * std::sin((s.theta_deg - s.alpha_deg) * rad_per_deg));
  advance_displayed(s, wrap_deg(s.phi_deg - phi_before), (1.0 - r) * spin + r * dive, dt);
  if (s.mean_rate_deg_s <= 0.0) {
    // The turn has stopped: the pilot flies out of the dive on the aerodynamic model.
    s.turn_rate_deg_s = 0.0;
    resume_normal_flight(ctx, s);
  }
}

}  // namespace rotary::analysis::trainer_detail

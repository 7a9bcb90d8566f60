#include "analysis/trainer/trainer_flight.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/aircraft/units.hpp"
#include "analysis/text/enum_names.hpp"

namespace rotary::analysis {

std::string_view trigger_kind_name(TriggerKind k) {
  constexpr EnumNames<TriggerKind, 6> names{{{{TriggerKind::time, "time"},
                                              {TriggerKind::after, "after"},
                                              {TriggerKind::aoa_units, "aoa_units"},
                                              {TriggerKind::phase, "phase"},
                                              {TriggerKind::turns, "turns"},
                                              {TriggerKind::stopped, "stopped"}}}};
  return names.name(k);
}

std::string_view longitudinal_mode_name(LongitudinalMode m) {
  constexpr EnumNames<LongitudinalMode, 3> names{{{{LongitudinalMode::manual, "manual"},
                                                   {LongitudinalMode::hold_level, "hold_level"},
                                                   {LongitudinalMode::pull_out, "pull_out"}}}};
  return names.name(m);
}

namespace {

// The scripted pilot: which step is next, the ramp in progress, the technique held.
class Pilot {
 public:
  Pilot(const std::vector<ScriptStep>& script, const TrainerState& s, double trim_deg) : script_(script) {
    controls_.stick_longitudinal = s.trim_stick;
    controls_.trim_deg = trim_deg;
    from_ = to_ = controls_;
    integral_ = s.trim_stick;
  }

  // The controls for the frame that starts in state s; a fired step is reported.
  PilotControls frame(const TrainerState& s, double turns, double aoa_units_now, double dt, TrainerFlight& out) {
    aoa_ = aoa_units_now;
    fire_due(s, turns, out);
    PilotControls c = ramp_at(s.t_s);
    if (mode_ != LongitudinalMode::manual) c.stick_longitudinal = technique(s, dt);
    controls_ = c;
    return c;
  }

 private:
  // The ramp in progress at time t (its end values once it is over).
  [[nodiscard]] PilotControls ramp_at(double t) const {
    const double f = ramp_s_ > 0.0 ? std::clamp((t - ramp_start_s_) / ramp_s_, 0.0, 1.0) : 1.0;
    PilotControls c;
    c.stick_longitudinal = from_.stick_longitudinal + f * (to_.stick_longitudinal - from_.stick_longitudinal);
    c.stick_lateral = from_.stick_lateral + f * (to_.stick_lateral - from_.stick_lateral);
    c.rudder = from_.rudder + f * (to_.rudder - from_.rudder);
    c.trim_deg = from_.trim_deg + f * (to_.trim_deg - from_.trim_deg);
    return c;
  }

  bool triggered(const ScriptStep& st, const TrainerState& s, double turns) const {
    switch (st.trigger) {
      case TriggerKind::time:
        return s.t_s >= st.value;
      case TriggerKind::after:
        return s.t_s >= last_fired_s_ + st.value;
      case TriggerKind::aoa_units:
        return s.phase == TrainerPhase::normal && s.ias_kt > 0.0 && aoa_ >= st.value;
      case TriggerKind::phase:
        return s.phase == st.phase;
      case TriggerKind::turns:
        return std::abs(turns) >= st.value;
      case TriggerKind::stopped:
        return stopped_;
    }
    return false;
  }

  void fire_due(const TrainerState& s, double turns, TrainerFlight& out) {
    if (s.phase == TrainerPhase::recovery) was_recovering_ = true;
    // The turn needle centred: the turn has stopped (or all but: under 5°/s).
    if (was_recovering_ && (s.phase == TrainerPhase::normal || std::abs(s.turn_rate_deg_s) < 5.0)) stopped_ = true;
    while (next_ < script_.size()) {
      const ScriptStep& st = script_[next_];
      if (!pending_) {
        if (!triggered(st, s, turns)) return;
        pending_ = s.t_s + st.delay_s;
      }
      if (s.t_s < *pending_) return;
      apply(st, s, out);
      pending_.reset();
      ++next_;
    }
  }

  void apply(const ScriptStep& st, const TrainerState& s, TrainerFlight& out) {
    // A new step starts from where the ramp before it is now (not from the last
    // frame's controls: a step that fires as that ramp ends must start at its end).
    from_ = ramp_at(s.t_s);
    if (mode_ != LongitudinalMode::manual) from_.stick_longitudinal = controls_.stick_longitudinal;
    to_ = from_;
    if (st.stick_longitudinal) {
      to_.stick_longitudinal = *st.stick_longitudinal;
      mode_ = LongitudinalMode::manual;
    }
    if (st.stick_lateral) to_.stick_lateral = *st.stick_lateral;
    if (st.rudder) to_.rudder = *st.rudder;
    if (st.trim_deg) to_.trim_deg = *st.trim_deg;
    if (st.longitudinal) {
      mode_ = *st.longitudinal;
      integral_ = controls_.stick_longitudinal;
      pull_out_g_ = st.pull_out_g;
      level_ = mode_ == LongitudinalMode::hold_level;
    }
    ramp_start_s_ = s.t_s;
    ramp_s_ = st.ramp_s;
    last_fired_s_ = s.t_s;
    if (st.recovery && !out.recovery_at_s) out.recovery_at_s = s.t_s;
    ++out.steps_fired;
    out.events.push_back({s.t_s, "step", st.note.empty() ? std::string(trigger_kind_name(st.trigger)) : st.note});
  }

  // The pilot's techniques, an integrating loop on the longitudinal stick: hold
  // level commands γ̇ = −γ/3 s; a pull-out commands the load factor until θ ≥ 0.
  double technique(const TrainerState& s, double dt) {
    const double gamma = s.theta_deg - s.alpha_deg * std::cos(s.phi_deg * rad_per_deg);
    const double gamma_rate = has_gamma_ ? (gamma - last_gamma_) / dt : 0.0;
    last_gamma_ = gamma;
    has_gamma_ = true;
    // The stick does nothing to the spin's equations: a loop closed on them would wind
    // up (and hand a full-aft stick to the aerodynamic model). It waits for normal flight.
    if (s.phase != TrainerPhase::normal) return integral_;
    if (mode_ == LongitudinalMode::pull_out && !level_ && s.theta_deg >= 0.0) level_ = true;
    if (level_) {
      integral_ += 0.3 * (-gamma / 3.0 - gamma_rate) * dt;
      integral_ = std::clamp(integral_, -1.0, 1.0);
      return integral_;
    }
    // A pull-out: proportional and integral on the load factor's error, the pull
    // held back from the stall (20 units AOA, 2 units a g of error).
    const double error = std::min(pull_out_g_ - s.load_factor, (20.0 - aoa_) / 2.0);
    integral_ = std::clamp(integral_ + 1.0 * error * dt, -1.0, 1.0);
    return std::clamp(integral_ + 0.5 * error, -1.0, 1.0);
  }

  const std::vector<ScriptStep>& script_;
  std::size_t next_ = 0;
  std::optional<double> pending_;
  double last_fired_s_ = 0.0;
  PilotControls controls_, from_, to_;
  double ramp_start_s_ = 0.0, ramp_s_ = 0.0;
  LongitudinalMode mode_ = LongitudinalMode::manual;
  double integral_ = 0.0, pull_out_g_ = 2.5, last_gamma_ = 0.0;
  bool has_gamma_ = false, level_ = false;
  bool was_recovering_ = false, stopped_ = false;
  double aoa_ = 0.0;  // the AOA indicator, units
};

void check(const TrainerFlightInputs& in) {
  if (in.context.parameters == nullptr) throw std::invalid_argument("trainer flight: no parameters");
  if (!(in.frame_s > 0.0 && in.frame_s <= 0.1))
    throw std::invalid_argument("trainer flight: frame_s must be in (0, 0.1] s");
  if (!(in.duration_s > 0.0)) throw std::invalid_argument("trainer flight: duration_s must be positive");
  if (!(in.output_interval_s > 0.0)) throw std::invalid_argument("trainer flight: output_interval_s must be positive");
}

}  // namespace

TrainerRow trainer_row(const TrainerState& s, const PilotControls& c, const TrainerParameters& p) {
  TrainerRow r;
  TimeHistoryRow& h = r.row;
  h.t_s = s.t_s;
  h.north_m = s.north_m;
  h.east_m = s.east_m;
  h.altitude_m = s.altitude_m;
  h.velocity_m_s = s.tas_m_s;
  h.alpha_deg = s.alpha_deg;
  h.beta_deg = s.beta_deg;
  h.phi_deg = s.phi_deg;
  h.theta_deg = s.theta_deg;
  h.psi_deg = s.psi_deg;
  h.p_rad_s = s.p_rad_s;
  h.q_rad_s = s.q_rad_s;
  h.r_rad_s = s.r_rad_s;
  h.omega_rad_s = s.turn_rate_deg_s * rad_per_deg;
  h.omega_filtered_rad_s = h.omega_rad_s;
  h.omega_b_2v = s.tas_m_s > 1.0 ? h.omega_rad_s * p.reference.span_m / (2.0 * s.tas_m_s) : 0.0;
  h.controls = surfaces_of(c, p.gearing);
  h.load_factor = s.load_factor;
  h.quaternion = {1.0, 0.0, 0.0, 0.0};
  r.phase = s.phase;
  r.aoa_units = aoa_units(p.instruments, s.alpha_deg);
  r.ias_kt = s.ias_kt;
  r.altitude_ft = s.altitude_m / m_per_ft;
  r.turn_needle = turn_needle(p.instruments, s.turn_rate_deg_s);
  r.uncovered_controls = s.uncovered_controls;
  return r;
}

TrainerFlight fly_trainer(const TrainerFlightInputs& in) {
  check(in);
  const TrainerParameters& p = *in.context.parameters;
  TrainerFlight out;
  TrainerState s = start_trainer(in.context, in.start, in.seed);
  Pilot pilot(in.script, s, in.start.trim_deg);
  const auto every = static_cast<std::size_t>(std::max(1.0, std::round(in.output_interval_s / in.frame_s)));
  const auto frames = static_cast<std::size_t>(std::ceil(in.duration_s / in.frame_s - 1e-9));
  double turns = 0.0;
  std::optional<double> stopped_at;
  FlightNotes notes;
  PilotControls c = pilot.frame(s, turns, aoa_units(p.instruments, s.alpha_deg), in.frame_s, out);
  out.rows.push_back(trainer_row(s, c, p));
  for (std::size_t i = 0; i < frames; ++i) {
    c = pilot.frame(s, turns, aoa_units(p.instruments, s.alpha_deg), in.frame_s, out);
    const TrainerPhase before = s.phase;
    step_trainer(in.context, s, c, in.frame_s);
    ++out.frames;
    if (out.departure_at_s || s.phase == TrainerPhase::entry) turns += s.turn_rate_deg_s * in.frame_s / 360.0;
    notes.after_frame(s, before, out);
    if ((i + 1) % every == 0) out.rows.push_back(trainer_row(s, c, p));
    if (before == TrainerPhase::recovery && s.phase == TrainerPhase::normal) stopped_at = s.t_s;
    if (stopped_at && in.stop_after_recovery_s && s.t_s >= *stopped_at + *in.stop_after_recovery_s) break;
    if (s.altitude_m <= 0.0) break;
  }
  return out;
}

void FlightNotes::after_frame(const TrainerState& s, TrainerPhase before, TrainerFlight& out) {
  if (s.phase != before) {
    out.events.push_back({s.t_s, "phase", std::string(trainer_phase_name(s.phase))});
    if (s.phase == TrainerPhase::entry && !out.departure_at_s) {
      out.departure_at_s = s.t_s;
      out.mode = s.mode;
      out.ksign = s.ksign;
    }
  }
  // A combination the parameters do not cover, said once it has been held half a
  // second (controls passing through one while they move are not news).
  if (!s.uncovered_controls) {
    uncovered_since_s_ = -1.0;
    uncovered_said_ = false;
    return;
  }
  if (uncovered_since_s_ < 0.0) uncovered_since_s_ = s.t_s;
  if (!uncovered_said_ && s.t_s - uncovered_since_s_ >= 0.5) {
    uncovered_said_ = true;
    out.events.push_back({uncovered_since_s_, "uncovered_controls",
                          "the parameters do not say what these controls do to this spin: it goes on unchanged"});
  }
}

SpinTrace trainer_trace(const TrainerFlight& f) {
  SpinTrace tr;
  const double from = f.departure_at_s.value_or(f.rows.empty() ? 0.0 : f.rows.front().row.t_s);
  for (const auto& r : f.rows) {
    if (r.row.t_s + 1e-9 < from) continue;
    const auto& h = r.row;
    tr.t_s.push_back(h.t_s);
    tr.altitude_m.push_back(h.altitude_m);
    tr.velocity_m_s.push_back(h.velocity_m_s);
    tr.alpha_deg.push_back(h.alpha_deg);
    tr.beta_deg.push_back(h.beta_deg);
    tr.phi_deg.push_back(h.phi_deg);
    tr.theta_deg.push_back(h.theta_deg);
    tr.p_rad_s.push_back(h.p_rad_s);
    tr.q_rad_s.push_back(h.q_rad_s);
    tr.r_rad_s.push_back(h.r_rad_s);
    tr.aoa_units.push_back(r.aoa_units);
    tr.ias_kt.push_back(r.ias_kt);
    tr.turn_needle.push_back(r.turn_needle);
    tr.load_factor.push_back(h.load_factor);
  }
  return tr;
}

SpinMetrics trainer_metrics(const TrainerFlight& f) {
  SpinMetricsInputs in;
  in.trace = trainer_trace(f);
  in.recovery_start_s = f.recovery_at_s;
  if (in.trace.t_s.size() < 2) return {};
  return spin_metrics(in);
}

}  // namespace rotary::analysis

#include "analysis/trainer/trainer_parameters.hpp"

#include <cmath>

#include "analysis/text/enum_names.hpp"

namespace rotary::analysis {

std::string_view spin_mode_kind_name(SpinModeKind k) {
  constexpr EnumNames<SpinModeKind, 2> names{
      {{{SpinModeKind::erect_spin, "erect_spin"}, {SpinModeKind::diving_spiral, "diving_spiral"}}}};
  return names.name(k);
}

std::string_view control_sense_name(ControlSense s) {
  constexpr EnumNames<ControlSense, 4> names{{{{ControlSense::any, "any"},
                                               {ControlSense::with_spin, "with"},
                                               {ControlSense::neutral, "neutral"},
                                               {ControlSense::against_spin, "against"}}}};
  return names.name(s);
}

std::string_view stick_sense_name(StickSense s) {
  constexpr EnumNames<StickSense, 4> names{{{{StickSense::any, "any"},
                                             {StickSense::aft, "aft"},
                                             {StickSense::neutral, "neutral"},
                                             {StickSense::forward, "forward"}}}};
  return names.name(s);
}

std::string_view recovery_effect_name(RecoveryEffect e) {
  constexpr EnumNames<RecoveryEffect, 3> names{{{{RecoveryEffect::recovers, "recovers"},
                                                 {RecoveryEffect::continues, "continues"},
                                                 {RecoveryEffect::not_covered, "not_covered"}}}};
  return names.name(e);
}

namespace {

void range(const Range& r, const std::string& field, bool positive) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) throw TrainerParameterError(field, "must be finite");
  if (r.lo > r.hi) throw TrainerParameterError(field, "lo is above hi");
  if (positive && !(r.lo > 0.0)) throw TrainerParameterError(field, "must be above 0");
}

void positive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v)) throw TrainerParameterError(field, "must be above 0");
}

void oscillation(const OscillationSpec& o, const std::string& field) {
  range(o.mean, field + ".mean", false);
  range(o.amplitude, field + ".amplitude", false);
  if (o.amplitude.lo < 0.0) throw TrainerParameterError(field + ".amplitude", "must not be negative");
  range(o.period_s, field + ".period_s", true);
}

void recovery_rule(const RecoveryRule& r, const std::string& field) {
  if (r.name.empty()) throw TrainerParameterError(field + ".name", "must not be empty");
  if (r.effect == RecoveryEffect::recovers) {
    if (!r.turns && !r.seconds) throw TrainerParameterError(field, "a rule that recovers needs turns or seconds");
    if (r.turns && r.seconds) throw TrainerParameterError(field, "give turns or seconds, not both");
    if (r.turns) range(*r.turns, field + ".turns", true);
    if (r.seconds) range(*r.seconds, field + ".seconds", true);
  } else if (r.turns || r.seconds) {
    throw TrainerParameterError(
        field, std::string("a rule that ") + std::string(recovery_effect_name(r.effect)) + " has no turns or seconds");
  }
}

void mode(const ModeParameters& m, const std::string& f) {
  range(m.roll_s, f + ".roll_s", true);
  range(m.entry_s, f + ".entry_s", true);
  range(m.entry_turns, f + ".entry_turns", true);
  range(m.entry_pitch_up_deg, f + ".entry_pitch_up_deg", false);
  range(m.entry_pitch_down_deg, f + ".entry_pitch_down_deg", false);
  range(m.incipient_phi_amplitude_deg, f + ".incipient_phi_amplitude_deg", false);
  range(m.seconds_per_turn, f + ".seconds_per_turn", true);
  range(m.turn_rate_amplitude_deg_s, f + ".turn_rate_amplitude_deg_s", false);
  oscillation(m.theta_deg, f + ".theta_deg");
  oscillation(m.alpha_deg, f + ".alpha_deg");
  oscillation(m.ias_kt, f + ".ias_kt");
  range(m.ias_time_constant_s, f + ".ias_time_constant_s", true);
  range(m.height_loss_per_turn_ft, f + ".height_loss_per_turn_ft", false);
  range(m.phi_period_s, f + ".phi_period_s", true);
  range(m.phi_amplitude_deg, f + ".phi_amplitude_deg", false);
  range(m.final_stage_s, f + ".final_stage_s", true);
  range(m.recovery_theta_deg, f + ".recovery_theta_deg", false);
  range(m.recovery_alpha_deg, f + ".recovery_alpha_deg", false);
  range(m.recovery_ias_kt, f + ".recovery_ias_kt", true);
  positive(m.stage_rate_deg_s, f + ".stage_rate_deg_s");
  if (m.entry_s.lo < m.roll_s.hi) throw TrainerParameterError(f + ".entry_s", "must not be shorter than roll_s");
  if (m.seconds_per_turn.lo * m.turn_rate_amplitude_deg_s.hi >= 360.0) {
    throw TrainerParameterError(f + ".turn_rate_amplitude_deg_s", "would reverse the turn");
  }
  if (m.recovery.empty()) throw TrainerParameterError(f + ".recovery", "must name at least one control combination");
  if (m.recovery.size() > 32) throw TrainerParameterError(f + ".recovery", "has more than 32 rules");
  for (std::size_t i = 0; i < m.recovery.size(); ++i) {
    recovery_rule(m.recovery[i], f + ".recovery[" + std::to_string(i) + "]");
  }
}

}  // namespace

void validate_trainer(const TrainerParameters& p) {
  if (p.name.empty()) throw TrainerParameterError("name", "must not be empty");
  positive(p.reference.span_m, "reference.span_m");
  positive(p.reference.area_m2, "reference.area_m2");
  positive(p.reference.chord_m, "reference.chord_m");
  positive(p.mass_case.mass_kg, "mass_case.mass_kg");
  positive(p.mass_case.iyy_kg_m2, "mass_case.iyy_kg_m2");
  positive(p.gearing.elevator_max_deg, "gearing.elevator_max_deg");
  positive(p.gearing.aileron_max_deg, "gearing.aileron_max_deg");
  positive(p.gearing.rudder_max_deg, "gearing.rudder_max_deg");
  if (p.gearing.trim_min_deg > p.gearing.trim_max_deg)
    throw TrainerParameterError("gearing.trim_min_deg", "is above trim_max_deg");
  positive(p.instruments.aoa_units_per_deg, "instruments.aoa_units_per_deg");
  positive(p.instruments.aoa_units_max, "instruments.aoa_units_max");
  positive(p.instruments.turn_needle_full_deg_s, "instruments.turn_needle_full_deg_s");
  positive(p.jet.cl_alpha_per_deg, "normal_flight.model.cl_alpha_per_deg");
  positive(p.jet.cl_max, "normal_flight.model.cl_max");
  positive(p.jet.roll_time_constant_s, "normal_flight.model.roll_time_constant_s");
  if (!(p.jet.cm_de_per_deg < 0.0))
    throw TrainerParameterError("normal_flight.model.cm_de_per_deg",
                                "must be negative (a down elevator pitches the nose down)");
  range(p.entry.gyration_s, "entry.gyration_s", true);
  range(p.entry.gyration_phi_amplitude_deg, "entry.gyration_phi_amplitude_deg", false);
  positive(p.entry.aoa_units, "entry.aoa_units");
  positive(p.loading.classic_min_external_fuel_lb, "loading.classic_min_external_fuel_lb");
  if (!p.erect_spin && !p.diving_spiral) throw TrainerParameterError("erect_spin", "a trainer needs a spin mode");
  if (p.erect_spin) mode(*p.erect_spin, "erect_spin");
  if (p.diving_spiral) mode(*p.diving_spiral, "diving_spiral");
}

}  // namespace rotary::analysis

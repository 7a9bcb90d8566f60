#pragma once
// A spin trainer's parameter set (issue 16; seed 001, "Simulation Method"): what the
// phase equations of trainer_model.hpp drive the displayed state to, per spin mode
// and phase; the turns (or seconds) to recover per control combination; the entry
// condition; the instrument scaling; the ranges each flight draws its random values
// from; and the aerodynamic model normal flight is flown on. A flight trainer needs
// nothing else to fly the spin: the JSON form is docs/TRAINER.md's schema.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

// A closed range a flight draws a value from (uniformly); lo == hi is a fixed value.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  [[nodiscard]] double at(double u01) const { return lo + (hi - lo) * u01; }
  [[nodiscard]] double mid() const { return 0.5 * (lo + hi); }
};

// A displayed variable that oscillates about a mean: x = mean + amplitude·sin(2πt/T).
struct OscillationSpec {
  Range mean;
  Range amplitude;
  Range period_s;
};

enum class SpinModeKind { erect_spin, diving_spiral };
std::string_view spin_mode_kind_name(SpinModeKind k);

// A control's sense relative to the spin (rudder, lateral stick) or to the stick's
// travel (longitudinal); `any` matches every position.
enum class ControlSense { any, with_spin, neutral, against_spin };
enum class StickSense { any, aft, neutral, forward };
std::string_view control_sense_name(ControlSense s);
std::string_view stick_sense_name(StickSense s);

// What a control combination does to a spin.
enum class RecoveryEffect {
  recovers,     // the spin stops in `turns` (or `seconds`) from the combination's application
  continues,    // the spin goes on (pro-spin controls)
  not_covered,  // the data say nothing: the spin goes on unchanged and the flight says so
};
std::string_view recovery_effect_name(RecoveryEffect e);

struct RecoveryRule {
  std::string name;    // "optimum", "all neutral", …
  std::string source;  // where the figure comes from: "Table A2 item 3", "simulation 12"
  ControlSense rudder = ControlSense::any;
  ControlSense lateral = ControlSense::any;
  StickSense longitudinal = StickSense::any;
  RecoveryEffect effect = RecoveryEffect::recovers;
  std::optional<Range> turns;    // recovers: turns from application to a stop, or …
  std::optional<Range> seconds;  // … seconds (a diving spiral, turning under 40°/s)
};

// Per spin mode, the targets of each phase (angles in degrees, rates in deg/s).
struct ModeParameters {
  // Entry and incipient spin (Eqs. 1–4): one roll in `roll_s` (t* − t0), then the
  // incipient oscillation; the spin is developed `entry_s` after departure, having
  // turned `entry_turns` times.
  Range roll_s;
  Range entry_s;
  Range entry_turns;
  Range entry_pitch_up_deg;           // the first pitch-up after departure
  Range entry_pitch_down_deg;         // the pitch-down after half the roll
  Range incipient_phi_amplitude_deg;  // φ_ac of Eq. 4 after the roll
  // Developed spin (Eqs. 5–6).
  Range seconds_per_turn;
  Range turn_rate_amplitude_deg_s;  // a hesitant spiral's turn rate oscillation; 0 for a steady spin
  OscillationSpec theta_deg;
  OscillationSpec alpha_deg;
  OscillationSpec ias_kt;
  Range ias_time_constant_s;  // how fast the mean airspeed is reached
  Range height_loss_per_turn_ft;
  Range phi_period_s;                      // T_φ
  Range phi_amplitude_deg;                 // φ'_ac with the lateral stick under a third
  double phi_amplitude_per_aileron = 3.0;  // φ'_ac = this·|δa| above a third (Eq. 6)
  double phi_amplitude_per_kt = 0.0;       // a spiral's amplitude growth with airspeed above the mean's low end
  double phi_amplitude_max_deg = 90.0;
  double forward_elevator_deg = 5.0;              // a₁: δe above it (trailing edge down) adds …
  double forward_phi_increase_deg = 0.0;          // … Δφ to φ_ac (Eq. 6) and …
  double forward_turn_rate_increase_deg_s = 0.0;  // … this to the turn rate (Table A2 item 9)
  // Recovery (Eqs. 7–10).
  std::vector<RecoveryRule> recovery;
  double stage_rate_deg_s = 40.0;  // the turn rate between the two stages
  Range final_stage_s;             // T_f: from stage_rate to a stop
  Range recovery_theta_deg;        // the attitude the recovery pitches to
  Range recovery_alpha_deg;        // α when the turn stops
  Range recovery_ias_kt;           // airspeed when the turn stops
};

// Table A1: which mode a loading spins in.
struct LoadingRule {
  double classic_min_external_fuel_lb = 2000.0;  // with tanks, more than this: erect spin
  // Below it (and above 0 with tanks) either may occur: erect with probability
  // fuel / classic_min (a stated choice; Table A1 says only "either").
  bool erect_needs_tanks = true;
};

// What starts a departure: AOA at or above `aoa_units` with the rudder over
// `min_rudder` of its travel and the stick aft of `min_aft_stick`; with the
// longitudinal trim below `min_trim_deg` the departure is a post-stall gyration and
// no spin (Table A2 items 1 and 4). With the lateral stick over `aileron_entry` and
// the rudder under `min_rudder`, a diving spiral in the aileron's direction (Table
// A3 item 5).
struct EntryRule {
  double aoa_units = 20.0;
  double min_rudder = 0.5;
  double min_aft_stick = 0.0;
  double min_trim_deg = 0.5;
  double aileron_entry = 0.5;
  Range gyration_s;  // how long a post-stall gyration lasts
  Range gyration_phi_amplitude_deg;
};

// The cockpit AOA indicator: units = offset + per_deg·α, pegged at `max_units`.
struct InstrumentScaling {
  double aoa_units_offset = 0.0;
  double aoa_units_per_deg = 1.0;
  double aoa_units_max = 30.0;
  double turn_needle_full_deg_s = 6.0;  // the needle's full deflection (pegged beyond)
};

// Pilot inputs to surfaces: full travel of each control gives these deflections
// (δe trailing edge up for aft stick, δa right aileron up for right stick, δr
// trailing edge right for right pedal: the signs of aircraft.hpp).
struct ControlGearing {
  double elevator_max_deg = 25.0;
  double aileron_max_deg = 20.0;
  double rudder_max_deg = 15.0;
  double trim_min_deg = -4.0;
  double trim_max_deg = 10.0;
  double elevator_per_trim_deg = 1.0;  // a degree of nose-up trim acts as this much up elevator
};

// The aerodynamic model normal flight is flown on.
enum class NormalFlightKind {
  jet,     // JetFlightModel: a small analytic model (jet_flight_model.hpp)
  sixdof,  // the aircraft's own 6-DOF on its aerodynamics (a trainer generated from data)
};

struct JetAeroParameters {
  double cl_alpha_per_deg = 0.05;
  double alpha_zero_lift_deg = -1.0;
  double alpha_stall_deg = 22.0;
  double cl_max = 1.15;
  double cd0 = 0.02;
  double induced_k = 0.12;
  double cm0 = 0.0;
  double cm_alpha_per_deg = -0.01;
  double cm_q = -8.0;  // per radian of q·c/2V
  double cm_de_per_deg = -0.012;
  double roll_rate_max_deg_s = 120.0;  // full lateral stick
  double roll_time_constant_s = 0.4;
  double idle_thrust_n = 3000.0;  // at sea level, falling with density
};

struct TrainerParameters {
  std::string name;
  std::string notes;
  ReferenceGeometry reference;
  MassCase mass_case;               // the basic aircraft; external tanks and fuel add to it
  double tank_empty_mass_lb = 0.0;  // each of two
  double external_fuel_max_lb = 0.0;
  NormalFlightKind normal_flight = NormalFlightKind::jet;
  JetAeroParameters jet;
  ControlGearing gearing;
  InstrumentScaling instruments;
  EntryRule entry;
  LoadingRule loading;
  std::optional<ModeParameters> erect_spin;
  std::optional<ModeParameters> diving_spiral;

  [[nodiscard]] const ModeParameters* mode(SpinModeKind k) const {
    const auto& m = k == SpinModeKind::erect_spin ? erect_spin : diving_spiral;
    return m ? &*m : nullptr;
  }
};

// A parameter set that cannot be flown: the field as a JSON path ("erect_spin.
// recovery[2].turns") and what is wrong with it.
class TrainerParameterError : public std::invalid_argument {
 public:
  TrainerParameterError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Throws TrainerParameterError: a range with lo > hi, a period or time constant not
// positive, no mode at all, a recovery rule that recovers with neither turns nor
// seconds, gearing or scaling that is zero.
void validate_trainer(const TrainerParameters& p);

}  // namespace rotary::analysis

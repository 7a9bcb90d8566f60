#pragma once
// A whole trainer flight, flown by a scripted pilot (issue 16): the Appendix's pilot
// technique as steps that fire on time, on the AOA indicator, on the phase or on the
// turns since departure, each setting some of the controls (ramped) — for the
// longitudinal stick also the pilot's closed-loop techniques: hold wings-level 1 g
// (decelerating at idle), or pull out of a dive at a load factor. The result is a
// time history with the trainer's own columns and what the metrics need.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/simulation/sixdof.hpp"
#include "analysis/simulation/spin_metrics.hpp"
#include "analysis/trainer/trainer_model.hpp"

namespace rotary::analysis {

enum class TriggerKind {
  time,       // t ≥ value
  after,      // value seconds after the previous step fired
  aoa_units,  // the AOA indicator at or above value
  phase,      // the trainer in `phase`
  turns,      // |turns since departure| ≥ value
  stopped,    // the turn has stopped after a recovery (back in normal flight)
};
std::string_view trigger_kind_name(TriggerKind k);

enum class LongitudinalMode {
  manual,      // the step's stick_longitudinal (or the one before)
  hold_level,  // the pilot holds wings-level flight (γ → 0) with the stick
  pull_out,    // the pilot pulls `pull_out_g` until the nose reaches the horizon, then holds level
};
std::string_view longitudinal_mode_name(LongitudinalMode m);

struct ScriptStep {
  TriggerKind trigger = TriggerKind::time;
  double value = 0.0;
  TrainerPhase phase = TrainerPhase::normal;  // for TriggerKind::phase
  double delay_s = 0.0;                       // after the trigger
  double ramp_s = 0.0;                        // the controls move linearly over this
  std::optional<double> stick_longitudinal, stick_lateral, rudder, trim_deg;
  std::optional<LongitudinalMode> longitudinal;  // a technique from here on
  double pull_out_g = 2.5;
  bool recovery = false;  // the item's input: where the metrics' recovery phase begins
  std::string note;
};

struct TrainerFlightInputs {
  TrainerContext context;
  TrainerStart start;
  std::uint64_t seed = 1;
  std::vector<ScriptStep> script;
  double duration_s = 120.0;
  double frame_s = 1.0 / 60.0;
  double output_interval_s = 0.05;  // rounded to whole frames
  // The flight ends once the turn has stopped and this long has passed (the pull-out
  // flown), or at the duration.
  std::optional<double> stop_after_recovery_s;
};

struct TrainerRow {
  TimeHistoryRow row;  // the 6-DOF's columns (its quaternion and table bits unused)
  TrainerPhase phase = TrainerPhase::normal;
  double aoa_units = 0.0;
  double ias_kt = 0.0;
  double altitude_ft = 0.0;
  double turn_needle = 0.0;
  bool uncovered_controls = false;
};

struct TrainerEvent {
  double t_s = 0.0;
  std::string kind;  // "phase", "step", "uncovered_controls"
  std::string detail;
};

struct TrainerFlight {
  std::vector<TrainerRow> rows;
  std::vector<TrainerEvent> events;
  std::optional<double> departure_at_s;
  std::optional<double> recovery_at_s;  // the first `recovery` step fired
  std::optional<SpinModeKind> mode;
  double ksign = 0.0;
  std::size_t frames = 0;
  std::size_t steps_fired = 0;
};

// What a flight notes as it goes: its phase changes, its departure (mode and side),
// a combination of controls the parameters do not cover once it has been held half a
// second. Called after every frame; a flight flown elsewhere frame by frame (a
// real-time session) keeps its notes the same way.
class FlightNotes {
 public:
  void after_frame(const TrainerState& s, TrainerPhase before, TrainerFlight& out);

 private:
  double uncovered_since_s_ = -1.0;  // < 0: covered now
  bool uncovered_said_ = false;
};

// A state as a history row (the surfaces the controls give, the instruments).
TrainerRow trainer_row(const TrainerState& s, const PilotControls& c, const TrainerParameters& p);

// Throws std::invalid_argument on inputs that cannot be flown (frame or duration not
// positive, a start below the stall speed).
TrainerFlight fly_trainer(const TrainerFlightInputs& in);

// The trace the spin metrics read: from the departure on (the spin's entry starts
// there; the flight before it is the approach to the stall), with the instruments.
SpinTrace trainer_trace(const TrainerFlight& f);
SpinMetrics trainer_metrics(const TrainerFlight& f);

}  // namespace rotary::analysis

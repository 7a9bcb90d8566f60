#pragma once
// A trainer's parameters fitted to an aircraft's 6-DOF flights (issue 16: what the
// paper's builders could not do, having only film and narratives). The developed
// spin's flight gives the targets of every phase; each recovery flight, flown from
// the same spin with one control combination, gives that combination's turns to
// recover (or says the spin goes on); combinations the data do not cover are named
// and left without turns. Pure: the flights are flown and measured by the caller.
#include <optional>
#include <string>
#include <vector>

#include "analysis/simulation/spin_metrics.hpp"
#include "analysis/trainer/trainer_parameters.hpp"

namespace rotary::analysis {

// One recovery combination, relative to the spin (rudder and lateral) and to the
// stick's travel; the 6-DOF's metrics and trace of its recovery flight when it
// was flown (covered by the data).
struct RecoveryFlight {
  std::string name;
  ControlSense rudder = ControlSense::neutral;
  ControlSense lateral = ControlSense::neutral;
  StickSense longitudinal = StickSense::neutral;
  bool covered = true;
  std::string source;  // "simulation 12"
  std::optional<SpinMetrics> metrics;
  std::optional<SpinTrace> trace;
  // Seconds from the recovery input until the controls read as this combination (a
  // ramp through the pro-spin side first): the trainer recovers from then, the 6-DOF's
  // turns count from the input.
  double lead_s = 0.0;
};

struct TrainerFitInputs {
  std::string name;
  ReferenceGeometry reference;
  MassCase mass_case;
  ControlGearing gearing;
  // The developed spin: entry from the glide with the pro-spin controls, held.
  SpinMetrics spin;
  SpinTrace spin_trace;
  std::string spin_source;
  double departure_alpha_deg = 0.0;  // α when the pro-spin rudder went in
  std::vector<RecoveryFlight> recoveries;
};

// A recovery flight more than half outside the aerodynamic data in its recovery:
// its combination is left not covered (its figures would be the table edges').
bool left_data(const SpinMetrics& m);

// Throws std::invalid_argument when the spin flight has no developed spin, or one
// more than half outside the aerodynamic data.
TrainerParameters fit_trainer(const TrainerFitInputs& in);

}  // namespace rotary::analysis

#pragma once
// The second half of generating a trainer (issue 16), once its 6-DOF flights have
// been flown: the parameters fitted to them, the trainer flown with the same control
// schedules and its metrics set against the 6-DOF's (the residuals), the acceptance
// card written for the aircraft from the 6-DOF's metrics (its "Table A2"), and that
// card run for 20 seeds.
#include <boost/json/object.hpp>

#include <map>
#include <string>
#include <vector>

#include "analysis/trainer/sixdof_normal_flight.hpp"
#include "server/simulations/history_codec.hpp"
#include "server/trainers/generation_plan.hpp"
#include "server/trainers/trainer_json.hpp"

namespace rotary::trainers {

struct FlownFlight {
  const PlannedFlight* plan = nullptr;
  store::Id simulation_id = 0;
  std::vector<simulations::HistoryRow> rows;
  analysis::SpinMetrics metrics;  // of the rows, with the plan's recovery input
};

struct GeneratedTrainer {
  TrainerDocument document;
  boost::json::object card;        // a trainer card (trainer_card_json.hpp's form)
  boost::json::object provenance;  // {simulations, residuals, acceptance, not_covered}
  bool reproduces = false;         // every residual within the tolerances
};

// Throws std::invalid_argument when the spin flight has no developed spin.
GeneratedTrainer build_generated_trainer(const GenerationPlan& plan, const std::vector<FlownFlight>& flown,
                                         const analysis::SixDofParameters& sixdof);

}  // namespace rotary::trainers

#pragma once
// A trainer flight as a simulation (issue 16): POST /api/v1/simulations with
// "dynamics": {"kind": "trainer", "trainer_id", "seed", "loading"}, a start, and the
// pilot's controls as a script (steps with triggers) or as knots in time (pilot
// inputs, or surface deflections as the 6-DOF takes them); checked field by field
// (json::FieldError) before anything is queued.
#include <boost/json/value.hpp>

#include <optional>
#include <string>

#include "server/simulations/simulation_request.hpp"
#include "server/store/trainer_repository.hpp"
#include "server/trainers/trainer_json.hpp"

namespace rotary::trainers {

// A stored trainer ready to fly: its parameters and, for one whose normal flight is
// its aircraft's 6-DOF, the 6-DOF's parameters (the aircraft's reference, the
// trainer's mass case, the aerodynamics the trainer names).
struct LoadedTrainer {
  store::TrainerRecord record;
  TrainerDocument document;
  std::optional<analysis::SixDofParameters> sixdof;
};

// Throws json::FieldError (at `field`) when there is no such trainer or its aircraft is gone.
LoadedTrainer load_trainer(store::Connection& c, store::Id id, const std::string& field);

bool is_trainer_request(const boost::json::value& body);
simulations::PreparedSimulation prepare_trainer_flight(store::Connection& c, const boost::json::value& body);

// Either kind of simulation request, by its "dynamics" (none: the 6-DOF).
simulations::PreparedSimulation prepare_any_simulation(store::Connection& c, const boost::json::value& body);
simulations::PreparedSimulation prepare_any_simulation_text(store::Connection& c, const std::string& text);

// Knots in time ([{t_s, stick_longitudinal, …}] or [{t_s, de_deg, da_deg, dr_deg}]) as
// script steps: each knot's values reached linearly from the knot before, the first
// at once; the recovery input at the first knot at or after `recovery_at_s`.
// Surface knots are flown at `trim_deg` (the start's), the stick giving the rest of
// δe; a pilot knot without trim_deg leaves the trim where it is.
std::vector<analysis::ScriptStep> script_of_knots(const boost::json::value& knots, const std::string& path,
                                                  const analysis::ControlGearing& gearing,
                                                  std::optional<double> recovery_at_s, double trim_deg = 0.0);

}  // namespace rotary::trainers

#pragma once
// A simulation request (POST /api/v1/simulations) made ready to run: the aircraft,
// mass case, aerodynamics, initial condition and control schedule, checked field by
// field (422 naming the field) before anything is queued.
#include <boost/json/value.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "analysis/simulation/sixdof.hpp"
#include "analysis/trainer/trainer_acceptance.hpp"
#include "server/json/input_error.hpp"
#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::simulations {

// A trainer flight (issue 16): the trainer's parameters, the 6-DOF that flies its
// normal flight when it has one, the scripted flight and its seed.
struct TrainerFlightJob {
  store::Id trainer_id = 0;
  analysis::TrainerParameters parameters;
  std::optional<analysis::SixDofParameters> sixdof;
  analysis::TrainerFlightSpec spec;
  std::uint64_t seed = 1;
};

// What to run, ready: the inputs of the integration, and when the recovery input
// comes (for the metrics' recovery phase); or a trainer flight.
struct PreparedSimulation {
  std::optional<store::Id> aircraft_id;  // none: a flight of a trainer that has no aircraft
  analysis::SimulationInputs inputs;
  std::optional<double> recovery_at_s;
  std::shared_ptr<const TrainerFlightJob> trainer;
};

// Errors are json::FieldError naming the member ("initial.dataset_id").

PreparedSimulation prepare_simulation(store::Connection& c, const boost::json::value& body);
// The same for a request kept as text (simulations taken up again at start); throws
// when it no longer can be (the aircraft is gone).
PreparedSimulation prepare_simulation_text(store::Connection& c, const std::string& request_json);

}  // namespace rotary::simulations

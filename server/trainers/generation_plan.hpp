#pragma once
// What generating a trainer from an aircraft's data flies (issue 16): the 6-DOF
// simulations — the developed spin (entry from a wings-level glide with the data's
// pro-spin controls, held) and one recovery from it per control combination the
// data cover — as simulation requests, checked before anything is queued.
#include <boost/json/value.hpp>

#include <optional>
#include <string>
#include <vector>

#include "analysis/trainer/trainer_fit.hpp"
#include "server/simulations/simulation_request.hpp"
#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::trainers {

struct PlannedFlight {
  std::string role;                      // "spin" or the combination's name
  analysis::RecoveryFlight combination;  // for a recovery
  boost::json::value request;            // POST /api/v1/simulations's body
  boost::json::value knots;              // its "controls"
  std::optional<double> recovery_at_s;
  simulations::PreparedSimulation prepared;  // the request made ready once, when planned
};

struct GenerationPlan {
  store::Id aircraft_id = 0;
  std::string name;
  analysis::MassCase mass_case;
  analysis::ReferenceGeometry reference;
  analysis::ControlGearing gearing;
  double direction = 1.0;  // +1 a right spin
  double velocity_m_s = 40.0;
  double altitude_m = 0.0;
  double rudder_at_s = 2.5;
  boost::json::value aero;             // as given (null: the GTM database)
  std::vector<PlannedFlight> flights;  // spin first
  std::vector<analysis::RecoveryFlight> not_covered;
};

// The body of POST /api/v1/aircraft/{id}/trainer: {aero?, mass_case_id? | mass_case?,
// direction?, altitude_m?, velocity_m_s?, name?, elevator_max_deg?, aileron_max_deg?,
// rudder_max_deg?}. Every simulation is prepared once here (json::FieldError naming
// the member: "aero.dataset_ids[1]").
GenerationPlan plan_generation(store::Connection& c, store::Id aircraft_id, const boost::json::value& body);

}  // namespace rotary::trainers

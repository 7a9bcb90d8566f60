#pragma once
// A trainer parameter set as JSON (docs/TRAINER.md; data/trainers/ta4j.json), read
// member by member (json::FieldError naming the member, "erect_spin.recovery[2].
// turns") and checked for sense (analysis::validate_trainer, its field kept), and
// written back in the same form.
#include <boost/json/object.hpp>
#include <boost/json/value.hpp>

#include <optional>

#include "analysis/trainer/trainer_parameters.hpp"
#include "server/json/input_error.hpp"

namespace rotary::trainers {

// What a parameter set names besides the equations' parameters: for a trainer whose
// normal flight is the aircraft's 6-DOF, the aircraft and its aerodynamics (the
// `aero` member of a simulation request), kept as given; and the traces of its
// numbers to their sources (free text per field).
struct TrainerDocument {
  analysis::TrainerParameters parameters;
  std::optional<long long> aircraft_id;
  boost::json::value aero;  // null: the GTM database (as a simulation's default)
  boost::json::object sources;
};

TrainerDocument read_trainer(const boost::json::value& v);
boost::json::object to_json(const TrainerDocument& d);

}  // namespace rotary::trainers

#pragma once
// A trainer's scripted flights and acceptance cards as JSON (docs/TRAINER.md;
// data/cards/ta4j-table-a2.json): the pilot's steps, a flight's start and loading,
// and the card — the spin test card format plus, per item, the flight it is checked
// on — read with json::FieldError naming the member; the acceptance result written.
#include <boost/json/object.hpp>
#include <boost/json/value.hpp>

#include <vector>

#include "analysis/trainer/trainer_acceptance.hpp"

namespace rotary::trainers {

std::vector<analysis::ScriptStep> read_script(const boost::json::value& v, const std::string& path);
analysis::TrainerLoading read_loading(const boost::json::value& v, const std::string& path);
analysis::TrainerStart read_start(const boost::json::value& v, const std::string& path);
analysis::TrainerFlightSpec read_flight_spec(const boost::json::value& v, const std::string& path);
analysis::TrainerCard read_trainer_card(const boost::json::value& v);

boost::json::object to_json(const analysis::AcceptanceResult& r);
boost::json::object to_json(const analysis::ScriptStep& s);
boost::json::object to_json(const analysis::TrainerFlightSpec& f);
boost::json::object to_json(const analysis::TrainerStart& s);
boost::json::object to_json(const analysis::TrainerLoading& l);

}  // namespace rotary::trainers

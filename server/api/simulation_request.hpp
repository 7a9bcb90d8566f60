#pragma once
// A simulation request (POST /api/v1/simulations) made ready to run: the aircraft,
// mass case, aerodynamics, initial condition and control schedule, checked field by
// field (422 naming the field) before anything is queued.
#include <boost/json/value.hpp>

#include <string>

#include "server/simulations/simulation_service.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::api {

simulations::PreparedSimulation prepare_simulation(store::Connection& c, const boost::json::value& body);
// The same for a request kept as text (simulations taken up again at start).
simulations::PreparedSimulation prepare_simulation_text(store::Connection& c, const std::string& request_json);

}  // namespace rotary::api

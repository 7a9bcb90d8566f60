#pragma once
// A simulation request (POST /api/v1/simulations) made ready to run: the aircraft,
// mass case, aerodynamics, initial condition and control schedule, checked field by
// field (422 naming the field) before anything is queued.
#include <boost/json/value.hpp>

#include "server/simulations/simulation_service.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::api {

simulations::PreparedSimulation prepare_simulation(store::Connection& c, const boost::json::value& body);

}  // namespace rotary::api

#pragma once
// The "aero" member of a simulation request: GTM's embedded database, or
// aerodynamics built from the aircraft's stored rotary-balance datasets plus
// imported forced-oscillation tables.
#include "analysis/aero/aero_model.hpp"
#include "server/json/field_reader.hpp"
#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::simulations {

// Errors are json::FieldError naming the member ("aero.dataset_ids[2]").
analysis::AeroModelPtr read_aero(store::Connection& c, json::FieldReader& aero, store::Id aircraft_id);

}  // namespace rotary::simulations

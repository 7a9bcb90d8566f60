#pragma once
// Spin metrics as JSON (kept with a simulation, and answered by the API).
#include <boost/json/object.hpp>

#include "analysis/simulation/spin_metrics.hpp"

namespace rotary::simulations {

boost::json::object to_json(const analysis::SpinMetrics& m);

}  // namespace rotary::simulations

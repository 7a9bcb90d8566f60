#pragma once
// The JSON of a steady-spin prediction: modes and the curves behind the figures.
#include <boost/json/object.hpp>

#include "analysis/spin_prediction.hpp"

namespace rotary::runs {

boost::json::object to_json(const analysis::SpinMode& m);
// {"modes": [...], "curves": {"right": {...}, "left": {...}}, "points_used", "density_kg_m3", "notes"}
boost::json::object to_json(const analysis::SpinPrediction& p);

}  // namespace rotary::runs

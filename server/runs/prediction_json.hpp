#pragma once
// The JSON of a steady-spin prediction: modes and the curves behind the figures,
// written for the API, the events and the store, and read back from the store.
#include <boost/json/object.hpp>
#include <boost/json/value.hpp>

#include "analysis/prediction/spin_prediction.hpp"

namespace rotary::runs {

boost::json::object to_json(const analysis::SpinMode& m);
// {"modes": [...], "curves": {"right": {...}, "left": {...}}, "points_used", "density_kg_m3", "notes"}
boost::json::object to_json(const analysis::SpinPrediction& p);

// What to_json wrote (a stored prediction), as the predictor returned it but for the
// curves' six significant digits. Throws std::invalid_argument on anything else.
analysis::SpinMode mode_from_json(const boost::json::value& v);
analysis::SpinPrediction prediction_from_json(const boost::json::value& v);

}  // namespace rotary::runs

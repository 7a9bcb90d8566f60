#pragma once
// Spin test cards and spin metrics as JSON (the card format: data/cards/*.json).
#include <boost/json/object.hpp>
#include <boost/json/value.hpp>

#include "analysis/spin_metrics.hpp"
#include "analysis/spin_test_card.hpp"

namespace rotary::api {

// Throws a 422 ApiError naming the field ("items[1].checks[0].quantity").
analysis::TestCard read_test_card(const boost::json::value& v);

boost::json::object to_json(const analysis::SpinMetrics& m);
boost::json::object to_json(const analysis::CardResult& r);

}  // namespace rotary::api

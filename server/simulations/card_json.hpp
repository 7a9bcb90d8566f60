#pragma once
// Spin test cards as JSON (the card format: data/cards/*.json) and their results.
#include <boost/json/object.hpp>
#include <boost/json/value.hpp>

#include "analysis/simulation/spin_test_card.hpp"
#include "server/json/input_error.hpp"

namespace rotary::simulations {

// Throws json::FieldError naming the field ("items[1].checks[0].quantity").
analysis::TestCard read_test_card(const boost::json::value& v);

boost::json::object to_json(const analysis::CardResult& r);

}  // namespace rotary::simulations

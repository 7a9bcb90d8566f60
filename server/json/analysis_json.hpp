#pragma once
// The JSON of the plain values of analysis/ that requests carry and responses show
// (reference geometry, mass case, control setting), read member by member and
// checked for physical sense (FieldError naming the member, "mass_cases[1].ixx_kg_m2").
#include <boost/json/object.hpp>

#include <cstddef>
#include <string>
#include <string_view>

#include "analysis/aircraft/aircraft.hpp"
#include "server/json/field_reader.hpp"

namespace rotary::json {

boost::json::object to_json(const analysis::ReferenceGeometry& ref);
boost::json::object to_json(const analysis::ControlSetting& c);
boost::json::object to_json(const analysis::MassCase& m);

// `reader` must be positioned on the object.
analysis::ReferenceGeometry read_reference(FieldReader reader);
analysis::MassCase read_mass_case(FieldReader reader);
analysis::ControlSetting read_controls(FieldReader reader);

// A name people gave: non-empty, at most `max_length` bytes, no control characters.
std::string read_name(FieldReader& r, std::string_view key, std::size_t max_length);

}  // namespace rotary::json

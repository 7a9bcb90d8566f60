#pragma once
// The API's JSON shapes for stored records, and the validated readers of the
// aircraft and configuration bodies (the plain values of analysis/ are in
// server/json/analysis_json.hpp).
#include <boost/json/object.hpp>
#include <boost/json/value.hpp>

#include "server/api/json_input.hpp"
#include "server/json/analysis_json.hpp"
#include "server/store/records.hpp"

namespace rotary::api {

boost::json::object to_json(const store::AircraftRecord& a);
boost::json::object to_json(const store::MassCaseRecord& m);
boost::json::object to_json(const store::ConfigurationRecord& c);
boost::json::object to_json(const store::DatasetRecord& d);
boost::json::object to_json(const store::StoredPoint& p);
boost::json::object to_json(const store::TokenRecord& t);

struct AircraftInput {
  std::string name;
  analysis::ReferenceGeometry reference;
  std::vector<analysis::MassCase> mass_cases;
};
AircraftInput read_aircraft(const boost::json::value& body);

struct ConfigurationInput {
  std::string name;
  std::vector<std::string> components;
};
ConfigurationInput read_configuration(const boost::json::value& body);
// Component codes of a build-up name made only of capital letters ("BWHV" → B W H V).
std::vector<std::string> components_from_name(const std::string& name);

Response json_response(int status, const boost::json::value& body);

}  // namespace rotary::api

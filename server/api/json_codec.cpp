#include "server/api/json_codec.hpp"

#include "server/json/json_text.hpp"
#include "server/runs/run_json.hpp"

#include "server/json/analysis_json.hpp"

#include <algorithm>

namespace rotary::api {

boost::json::object to_json(const store::AircraftRecord& a) {
  return {{"id", a.id}, {"name", a.name}, {"reference", json::to_json(a.reference)}, {"created_at", a.created_at}};
}

boost::json::object to_json(const store::MassCaseRecord& r) {
  boost::json::object o{{"id", r.id}, {"aircraft_id", r.aircraft_id}};
  for (const auto& kv : json::to_json(r.mass_case)) o[kv.key()] = kv.value();
  o["updated_at"] = r.updated_at;
  return o;
}

boost::json::object to_json(const store::ConfigurationRecord& c) {
  boost::json::array components;
  for (const auto& s : c.components) components.emplace_back(s);
  return {{"id", c.id},
          {"aircraft_id", c.aircraft_id},
          {"name", c.name},
          {"components", std::move(components)},
          {"created_at", c.created_at}};
}

boost::json::object to_json(const store::DatasetRecord& d) {
  return {{"id", d.id},
          {"configuration_id", d.configuration_id},
          {"configuration", d.configuration_name},
          {"aircraft_id", d.aircraft_id},
          {"controls", json::to_json(d.controls)},
          {"source", d.source},
          {"created_at", d.created_at},
          {"points", d.point_count}};
}

boost::json::object to_json(const store::StoredPoint& sp) {
  const auto& p = sp.point;
  boost::json::object o{{"seq", sp.seq},
                        {"alpha_deg", p.alpha_deg},
                        {"beta_deg", p.beta_deg},
                        {"omega_b_2v", p.omega_b_2v},
                        {"de_deg", p.controls.de_deg},
                        {"da_deg", p.controls.da_deg},
                        {"dr_deg", p.controls.dr_deg}};
  runs::add_coefficients(o, p);
  o["flags"] = sp.flags;
  o["flag_names"] = runs::flag_list(sp.flags);
  o["source"] = sp.source;
  o["measured_at"] = sp.measured_at;
  return o;
}

boost::json::object to_json(const store::TokenRecord& t) {
  boost::json::object o{
      {"id", t.id}, {"name", t.name}, {"role", store::role_name(t.role)}, {"created_at", t.created_at}};
  if (t.revoked_at) {
    o["revoked_at"] = *t.revoked_at;
  } else {
    o["revoked_at"] = nullptr;
  }
  return o;
}

AircraftInput read_aircraft(const boost::json::value& body) {
  json::FieldReader r(body, "");
  AircraftInput in;
  in.name = json::read_name(r, "name", 200);
  in.reference = json::read_reference(r.object("reference"));
  if (const auto* mcs = r.optional_value("mass_cases"); mcs != nullptr && !mcs->is_null()) {
    const auto* arr = mcs->if_array();
    if (arr == nullptr) throw json::FieldError("mass_cases", "must be an array");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      in.mass_cases.push_back(
          json::read_mass_case(json::FieldReader((*arr)[i], "mass_cases[" + std::to_string(i) + "]")));
    }
  }
  r.finish();
  return in;
}

std::vector<std::string> components_from_name(const std::string& name) {
  std::vector<std::string> out;
  if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= 'A' && c <= 'Z'; })) {
    return out;
  }
  for (char c : name) out.emplace_back(1, c);
  return out;
}

ConfigurationInput read_configuration(const boost::json::value& body) {
  json::FieldReader r(body, "");
  ConfigurationInput in;
  in.name = json::read_name(r, "name", 100);
  if (r.has("components")) {
    in.components = r.string_array("components");
    for (std::size_t i = 0; i < in.components.size(); ++i) {
      const auto& c = in.components[i];
      const bool ok = !c.empty() && c.size() <= 16 && std::all_of(c.begin(), c.end(), [](unsigned char ch) {
        return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '+';
      });
      if (!ok) {
        throw json::FieldError("components[" + std::to_string(i) + "]",
                               "must be 1 to 16 letters, digits, '_', '-' or '+'");
      }
    }
  } else {
    in.components = components_from_name(in.name);
  }
  r.finish();
  return in;
}

Response json_response(int status, const boost::json::value& body) {
  Response r;
  r.status = status;
  r.content_type = "application/json";
  r.body = json::to_json_text(body);
  return r;
}

}  // namespace rotary::api

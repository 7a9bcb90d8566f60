#include "server/json/analysis_json.hpp"

#include <algorithm>
#include <optional>

#include "analysis/aircraft/validation.hpp"

namespace rotary::json {
namespace {

void raise(const std::string& prefix, const std::optional<analysis::FieldProblem>& problem) {
  if (problem) throw FieldError(prefix.empty() ? problem->field : prefix + "." + problem->field, problem->message);
}

}  // namespace

std::string read_name(FieldReader& r, std::string_view key, std::size_t max_length) {
  std::string name = r.string(key);
  if (name.size() > max_length) {
    throw FieldError(r.path_of(key), "is longer than " + std::to_string(max_length) + " characters");
  }
  if (std::any_of(name.begin(), name.end(), [](unsigned char c) { return c < 0x20; })) {
    throw FieldError(r.path_of(key), "contains control characters");
  }
  return name;
}

boost::json::object to_json(const analysis::ReferenceGeometry& ref) {
  return {{"span_m", ref.span_m},
          {"area_m2", ref.area_m2},
          {"chord_m", ref.chord_m},
          {"mrc_x_frac_chord", ref.mrc_x_frac_chord}};
}

boost::json::object to_json(const analysis::MassCase& m) {
  return {{"name", m.name},
          {"mass_kg", m.mass_kg},
          {"ixx_kg_m2", m.ixx_kg_m2},
          {"iyy_kg_m2", m.iyy_kg_m2},
          {"izz_kg_m2", m.izz_kg_m2},
          {"ixz_kg_m2", m.ixz_kg_m2},
          {"cg_x_frac_chord", m.cg_x_frac_chord},
          {"altitude_m", m.altitude_m}};
}

boost::json::object to_json(const analysis::ControlSetting& c) {
  return {{"de_deg", c.de_deg}, {"da_deg", c.da_deg}, {"dr_deg", c.dr_deg}};
}

analysis::ReferenceGeometry read_reference(FieldReader r) {
  analysis::ReferenceGeometry ref;
  ref.span_m = r.number("span_m");
  ref.area_m2 = r.number("area_m2");
  ref.chord_m = r.number("chord_m");
  ref.mrc_x_frac_chord = r.number("mrc_x_frac_chord");
  r.finish();
  raise(r.path(), analysis::check_reference(ref));
  return ref;
}

analysis::MassCase read_mass_case(FieldReader r) {
  analysis::MassCase m;
  m.name = read_name(r, "name", 200);
  m.mass_kg = r.number("mass_kg");
  m.ixx_kg_m2 = r.number("ixx_kg_m2");
  m.iyy_kg_m2 = r.number("iyy_kg_m2");
  m.izz_kg_m2 = r.number("izz_kg_m2");
  m.ixz_kg_m2 = r.optional_number("ixz_kg_m2").value_or(0.0);
  m.cg_x_frac_chord = r.number("cg_x_frac_chord");
  m.altitude_m = r.number("altitude_m");
  r.finish();
  raise(r.path(), analysis::check_mass_case(m));
  return m;
}

analysis::ControlSetting read_controls(FieldReader r) {
  analysis::ControlSetting c;
  c.de_deg = r.optional_number("de_deg").value_or(0.0);
  c.da_deg = r.optional_number("da_deg").value_or(0.0);
  c.dr_deg = r.optional_number("dr_deg").value_or(0.0);
  r.finish();
  raise(r.path(), analysis::check_controls(c));
  return c;
}

}  // namespace rotary::json

#include "server/store/aircraft_repository.hpp"

namespace rotary::store {
namespace {

constexpr const char* aircraft_select =
    "SELECT id, name, span_m, area_m2, chord_m, mrc_x_frac_chord, created_at FROM aircraft ";

AircraftRecord read_aircraft(const Statement& st) {
  Row row(st);
  AircraftRecord a;
  a.id = row.integer();
  a.name = row.text();
  a.reference.span_m = row.real();
  a.reference.area_m2 = row.real();
  a.reference.chord_m = row.real();
  a.reference.mrc_x_frac_chord = row.real();
  a.created_at = row.text();
  return a;
}

constexpr const char* mass_case_select =
    "SELECT id, aircraft_id, name, mass_kg, ixx_kg_m2, iyy_kg_m2, izz_kg_m2, ixz_kg_m2, cg_x_frac_chord, "
    "altitude_m, updated_at FROM mass_case ";

MassCaseRecord read_mass_case(const Statement& st) {
  Row row(st);
  MassCaseRecord r;
  r.id = row.integer();
  r.aircraft_id = row.integer();
  auto& m = r.mass_case;
  m.name = row.text();
  m.mass_kg = row.real();
  m.ixx_kg_m2 = row.real();
  m.iyy_kg_m2 = row.real();
  m.izz_kg_m2 = row.real();
  m.ixz_kg_m2 = row.real();
  m.cg_x_frac_chord = row.real();
  m.altitude_m = row.real();
  r.updated_at = row.text();
  return r;
}

std::string join_components(const std::vector<std::string>& components) {
  std::string out;
  for (const auto& c : components) {
    if (!out.empty()) out += ',';
    out += c;
  }
  return out;
}

std::vector<std::string> split_components(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    out.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

constexpr const char* configuration_select =
    "SELECT id, aircraft_id, name, components, created_at, model_json FROM configuration ";

ConfigurationRecord read_configuration(const Statement& st) {
  Row row(st);
  ConfigurationRecord r;
  r.id = row.integer();
  r.aircraft_id = row.integer();
  r.name = row.text();
  r.components = split_components(row.text());
  r.created_at = row.text();
  r.model_json = row.optional_text();
  return r;
}

}  // namespace

Id insert_aircraft(Connection& c, const std::string& name, const analysis::ReferenceGeometry& ref) {
  c.cached("INSERT INTO aircraft(name, span_m, area_m2, chord_m, mrc_x_frac_chord) VALUES (?,?,?,?,?)")
      .bind_all(name, ref.span_m, ref.area_m2, ref.chord_m, ref.mrc_x_frac_chord)
      .run();
  return c.last_insert_rowid();
}

std::vector<AircraftRecord> list_aircraft(Connection& c) {
  return all_rows(c.cached(std::string(aircraft_select) + "ORDER BY id"), read_aircraft);
}

std::optional<AircraftRecord> find_aircraft(Connection& c, Id id) {
  return first_row(c.cached(std::string(aircraft_select) + "WHERE id = ?").bind_all(id), read_aircraft);
}

Id insert_mass_case(Connection& c, Id aircraft_id, const analysis::MassCase& m) {
  c.cached(
       "INSERT INTO mass_case(aircraft_id, name, mass_kg, ixx_kg_m2, iyy_kg_m2, izz_kg_m2, ixz_kg_m2, "
       "cg_x_frac_chord, altitude_m) VALUES (?,?,?,?,?,?,?,?,?)")
      .bind_all(aircraft_id, m.name, m.mass_kg, m.ixx_kg_m2, m.iyy_kg_m2, m.izz_kg_m2, m.ixz_kg_m2, m.cg_x_frac_chord,
                m.altitude_m)
      .run();
  return c.last_insert_rowid();
}

std::optional<MassCaseRecord> find_mass_case(Connection& c, Id id) {
  return first_row(c.cached(std::string(mass_case_select) + "WHERE id = ?").bind_all(id), read_mass_case);
}

std::vector<MassCaseRecord> list_mass_cases(Connection& c, Id aircraft_id) {
  return all_rows(c.cached(std::string(mass_case_select) + "WHERE aircraft_id = ? ORDER BY id").bind_all(aircraft_id),
                  read_mass_case);
}

bool update_mass_case(Connection& c, Id id, const analysis::MassCase& m) {
  c.cached(
       "UPDATE mass_case SET name = ?, mass_kg = ?, ixx_kg_m2 = ?, iyy_kg_m2 = ?, izz_kg_m2 = ?, ixz_kg_m2 = ?, "
       "cg_x_frac_chord = ?, altitude_m = ?, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?")
      .bind_all(m.name, m.mass_kg, m.ixx_kg_m2, m.iyy_kg_m2, m.izz_kg_m2, m.ixz_kg_m2, m.cg_x_frac_chord, m.altitude_m,
                id)
      .run();
  return c.changes() > 0;
}

bool delete_mass_case(Connection& c, Id id) {
  c.cached("DELETE FROM mass_case WHERE id = ?").bind_all(id).run();
  return c.changes() > 0;
}

Id insert_configuration(Connection& c, Id aircraft_id, const std::string& name,
                        const std::vector<std::string>& components, const std::optional<std::string>& model_json) {
  c.cached("INSERT INTO configuration(aircraft_id, name, components, model_json) VALUES (?,?,?,?)")
      .bind_all(aircraft_id, name, join_components(components), model_json)
      .run();
  return c.last_insert_rowid();
}

std::optional<ConfigurationRecord> find_configuration(Connection& c, Id id) {
  return first_row(c.cached(std::string(configuration_select) + "WHERE id = ?").bind_all(id), read_configuration);
}

std::optional<ConfigurationRecord> find_configuration_by_name(Connection& c, Id aircraft_id, const std::string& name) {
  return first_row(
      c.cached(std::string(configuration_select) + "WHERE aircraft_id = ? AND name = ?").bind_all(aircraft_id, name),
      read_configuration);
}

std::vector<ConfigurationRecord> list_configurations(Connection& c, Id aircraft_id) {
  return all_rows(
      c.cached(std::string(configuration_select) + "WHERE aircraft_id = ? ORDER BY id").bind_all(aircraft_id),
      read_configuration);
}

}  // namespace rotary::store

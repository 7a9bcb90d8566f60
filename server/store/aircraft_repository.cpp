#include "server/store/aircraft_repository.hpp"

namespace rotary::store {
namespace {

constexpr const char* aircraft_columns = "id, name, span_m, area_m2, chord_m, mrc_x_frac_chord, created_at";

AircraftRecord read_aircraft(const Statement& st) {
  AircraftRecord a;
  a.id = st.get_int64(0);
  a.name = st.get_text(1);
  a.reference = {st.get_double(2), st.get_double(3), st.get_double(4), st.get_double(5)};
  a.created_at = st.get_text(6);
  return a;
}

constexpr const char* mass_case_columns =
    "id, aircraft_id, name, mass_kg, ixx_kg_m2, iyy_kg_m2, izz_kg_m2, ixz_kg_m2, cg_x_frac_chord, altitude_m, "
    "updated_at";

MassCaseRecord read_mass_case(const Statement& st) {
  MassCaseRecord r;
  r.id = st.get_int64(0);
  r.aircraft_id = st.get_int64(1);
  auto& m = r.mass_case;
  m.name = st.get_text(2);
  m.mass_kg = st.get_double(3);
  m.ixx_kg_m2 = st.get_double(4);
  m.iyy_kg_m2 = st.get_double(5);
  m.izz_kg_m2 = st.get_double(6);
  m.ixz_kg_m2 = st.get_double(7);
  m.cg_x_frac_chord = st.get_double(8);
  m.altitude_m = st.get_double(9);
  r.updated_at = st.get_text(10);
  return r;
}

void bind_mass_case(Statement& st, int first, const analysis::MassCase& m) {
  st.bind(first, m.name)
      .bind(first + 1, m.mass_kg)
      .bind(first + 2, m.ixx_kg_m2)
      .bind(first + 3, m.iyy_kg_m2)
      .bind(first + 4, m.izz_kg_m2)
      .bind(first + 5, m.ixz_kg_m2)
      .bind(first + 6, m.cg_x_frac_chord)
      .bind(first + 7, m.altitude_m);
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

constexpr const char* configuration_columns = "id, aircraft_id, name, components, created_at, model_json";

ConfigurationRecord read_configuration(const Statement& st) {
  return {st.get_int64(0), st.get_int64(1),        st.get_text(2), split_components(st.get_text(3)),
          st.get_text(4),  st.get_optional_text(5)};
}

}  // namespace

Id insert_aircraft(Connection& c, const std::string& name, const analysis::ReferenceGeometry& ref) {
  auto& st = c.cached("INSERT INTO aircraft(name, span_m, area_m2, chord_m, mrc_x_frac_chord) VALUES (?,?,?,?,?)");
  st.bind(1, name).bind(2, ref.span_m).bind(3, ref.area_m2).bind(4, ref.chord_m).bind(5, ref.mrc_x_frac_chord);
  st.run();
  return c.last_insert_rowid();
}

std::vector<AircraftRecord> list_aircraft(Connection& c) {
  auto& st = c.cached(std::string("SELECT ") + aircraft_columns + " FROM aircraft ORDER BY id");
  std::vector<AircraftRecord> out;
  while (st.step()) out.push_back(read_aircraft(st));
  return out;
}

std::optional<AircraftRecord> find_aircraft(Connection& c, Id id) {
  auto& st = c.cached(std::string("SELECT ") + aircraft_columns + " FROM aircraft WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_aircraft(st);
}

Id insert_mass_case(Connection& c, Id aircraft_id, const analysis::MassCase& mc) {
  auto& st = c.cached(
      "INSERT INTO mass_case(aircraft_id, name, mass_kg, ixx_kg_m2, iyy_kg_m2, izz_kg_m2, ixz_kg_m2, "
      "cg_x_frac_chord, altitude_m) VALUES (?,?,?,?,?,?,?,?,?)");
  st.bind(1, aircraft_id);
  bind_mass_case(st, 2, mc);
  st.run();
  return c.last_insert_rowid();
}

std::optional<MassCaseRecord> find_mass_case(Connection& c, Id id) {
  auto& st = c.cached(std::string("SELECT ") + mass_case_columns + " FROM mass_case WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_mass_case(st);
}

std::vector<MassCaseRecord> list_mass_cases(Connection& c, Id aircraft_id) {
  auto& st = c.cached(std::string("SELECT ") + mass_case_columns + " FROM mass_case WHERE aircraft_id = ? ORDER BY id");
  st.bind(1, aircraft_id);
  std::vector<MassCaseRecord> out;
  while (st.step()) out.push_back(read_mass_case(st));
  return out;
}

bool update_mass_case(Connection& c, Id id, const analysis::MassCase& mc) {
  auto& st = c.cached(
      "UPDATE mass_case SET name = ?, mass_kg = ?, ixx_kg_m2 = ?, iyy_kg_m2 = ?, izz_kg_m2 = ?, ixz_kg_m2 = ?, "
      "cg_x_frac_chord = ?, altitude_m = ?, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?");
  bind_mass_case(st, 1, mc);
  st.bind(9, id);
  st.run();
  return c.changes() > 0;
}

bool delete_mass_case(Connection& c, Id id) {
  auto& st = c.cached("DELETE FROM mass_case WHERE id = ?");
  st.bind(1, id).run();
  return c.changes() > 0;
}

Id insert_configuration(Connection& c, Id aircraft_id, const std::string& name,
                        const std::vector<std::string>& components, const std::optional<std::string>& model_json) {
  auto& st = c.cached("INSERT INTO configuration(aircraft_id, name, components, model_json) VALUES (?,?,?,?)");
  st.bind(1, aircraft_id).bind(2, name).bind(3, join_components(components)).bind(4, model_json).run();
  return c.last_insert_rowid();
}

std::optional<ConfigurationRecord> find_configuration(Connection& c, Id id) {
  auto& st = c.cached(std::string("SELECT ") + configuration_columns + " FROM configuration WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_configuration(st);
}

std::optional<ConfigurationRecord> find_configuration_by_name(Connection& c, Id aircraft_id, const std::string& name) {
  auto& st = c.cached(std::string("SELECT ") + configuration_columns +
                      " FROM configuration WHERE aircraft_id = ? AND name = ?");
  st.bind(1, aircraft_id).bind(2, name);
  if (!st.step()) return std::nullopt;
  return read_configuration(st);
}

std::vector<ConfigurationRecord> list_configurations(Connection& c, Id aircraft_id) {
  auto& st = c.cached(std::string("SELECT ") + configuration_columns +
                      " FROM configuration WHERE aircraft_id = ? ORDER BY id");
  st.bind(1, aircraft_id);
  std::vector<ConfigurationRecord> out;
  while (st.step()) out.push_back(read_configuration(st));
  return out;
}

}  // namespace rotary::store

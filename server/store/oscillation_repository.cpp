#include "server/store/oscillation_repository.hpp"

namespace rotary::store {
namespace {

constexpr const char* select_table =
    "SELECT id, aircraft_id, name, rate, outputs, alpha_count, rate_count, token_id, created_at "
    "FROM oscillation_table ";

OscillationTableRecord read_table(const Statement& st) {
  Row row(st);
  OscillationTableRecord r;
  r.id = row.integer();
  r.aircraft_id = row.integer();
  r.name = row.text();
  r.rate = row.text();
  r.outputs = row.text();
  r.alpha_count = row.integer();
  r.rate_count = row.integer();
  r.token_id = row.optional_integer();
  r.created_at = row.text();
  return r;
}

}  // namespace

Id insert_oscillation_table(Connection& c, const OscillationTableRecord& r, const std::string& csv) {
  c.cached(
       "INSERT INTO oscillation_table(aircraft_id, name, rate, outputs, alpha_count, rate_count, csv, token_id) "
       "VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
      .bind_all(r.aircraft_id, r.name, r.rate, r.outputs, r.alpha_count, r.rate_count, csv, r.token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<OscillationTableRecord> find_oscillation_table(Connection& c, Id id) {
  return first_row(c.cached(std::string(select_table) + "WHERE id = ?").bind_all(id), read_table);
}

std::optional<OscillationTableRecord> find_oscillation_table_by_name(Connection& c, Id aircraft_id,
                                                                     const std::string& name) {
  return first_row(
      c.cached(std::string(select_table) + "WHERE aircraft_id = ? AND name = ?").bind_all(aircraft_id, name),
      read_table);
}

std::vector<OscillationTableRecord> list_oscillation_tables(Connection& c, Id aircraft_id) {
  return all_rows(c.cached(std::string(select_table) + "WHERE aircraft_id = ? ORDER BY id").bind_all(aircraft_id),
                  read_table);
}

std::optional<std::string> oscillation_table_csv(Connection& c, Id id) {
  return first_row(c.cached("SELECT csv FROM oscillation_table WHERE id = ?").bind_all(id),
                   [](const Statement& st) { return st.get_text(0); });
}

}  // namespace rotary::store

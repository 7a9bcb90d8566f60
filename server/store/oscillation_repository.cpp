#include "server/store/oscillation_repository.hpp"

namespace rotary::store {
namespace {

constexpr const char* select_table =
    "SELECT id, aircraft_id, name, rate, outputs, alpha_count, rate_count, token_id, created_at "
    "FROM oscillation_table ";

OscillationTableRecord read_table(const Statement& st) {
  OscillationTableRecord r;
  r.id = st.get_int64(0);
  r.aircraft_id = st.get_int64(1);
  r.name = st.get_text(2);
  r.rate = st.get_text(3);
  r.outputs = st.get_text(4);
  r.alpha_count = st.get_int64(5);
  r.rate_count = st.get_int64(6);
  r.token_id = st.get_optional_int64(7);
  r.created_at = st.get_text(8);
  return r;
}

}  // namespace

Id insert_oscillation_table(Connection& c, const OscillationTableRecord& r, const std::string& csv) {
  auto& st = c.cached(
      "INSERT INTO oscillation_table(aircraft_id, name, rate, outputs, alpha_count, rate_count, csv, token_id) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, r.aircraft_id)
      .bind(2, r.name)
      .bind(3, r.rate)
      .bind(4, r.outputs)
      .bind(5, r.alpha_count)
      .bind(6, r.rate_count)
      .bind(7, csv)
      .bind(8, r.token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<OscillationTableRecord> find_oscillation_table(Connection& c, Id id) {
  auto& st = c.cached(std::string(select_table) + "WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_table(st);
}

std::optional<OscillationTableRecord> find_oscillation_table_by_name(Connection& c, Id aircraft_id,
                                                                     const std::string& name) {
  auto& st = c.cached(std::string(select_table) + "WHERE aircraft_id = ? AND name = ?");
  st.bind(1, aircraft_id).bind(2, name);
  if (!st.step()) return std::nullopt;
  return read_table(st);
}

std::vector<OscillationTableRecord> list_oscillation_tables(Connection& c, Id aircraft_id) {
  auto& st = c.cached(std::string(select_table) + "WHERE aircraft_id = ? ORDER BY id");
  st.bind(1, aircraft_id);
  std::vector<OscillationTableRecord> out;
  while (st.step()) out.push_back(read_table(st));
  return out;
}

std::optional<std::string> oscillation_table_csv(Connection& c, Id id) {
  auto& st = c.cached("SELECT csv FROM oscillation_table WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return st.get_text(0);
}

}  // namespace rotary::store

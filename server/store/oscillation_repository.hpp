#pragma once
// Imported forced-oscillation tables (schema 0006), by aircraft.
#include <optional>
#include <string>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

struct OscillationTableRecord {
  Id id = 0;
  Id aircraft_id = 0;
  std::string name;
  std::string rate;     // p_hat, q_hat or r_hat
  std::string outputs;  // e.g. "dCY,dCl,dCn"
  std::int64_t alpha_count = 0;
  std::int64_t rate_count = 0;
  std::optional<Id> token_id;
  std::string created_at;
};

// The record's id, aircraft_id and created_at are ignored; throws SqliteError with
// a constraint code when the aircraft already has a table of that name.
Id insert_oscillation_table(Connection& c, const OscillationTableRecord& r, const std::string& csv);
std::optional<OscillationTableRecord> find_oscillation_table(Connection& c, Id id);
std::optional<OscillationTableRecord> find_oscillation_table_by_name(Connection& c, Id aircraft_id,
                                                                     const std::string& name);
std::vector<OscillationTableRecord> list_oscillation_tables(Connection& c, Id aircraft_id);
std::optional<std::string> oscillation_table_csv(Connection& c, Id id);

}  // namespace rotary::store

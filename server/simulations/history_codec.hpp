#pragma once
// A 6-DOF time history as stored (packed doubles) and as exported (CSV, JSON), and
// the trace the spin metrics read from it.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/simulation/sixdof.hpp"
#include "analysis/simulation/spin_metrics.hpp"

namespace rotary::simulations {

// outside_data: 1 where the row is outside any table of the aerodynamic data, 0
// inside. outside_tables: stored as the row's table bit set (exact in a double),
// exported as the names of those tables, ';'-separated, in the order of the
// metrics' envelope.tables. Histories stored before issue 14 have neither: read
// back, both are empty (unknown).
inline constexpr std::array<std::string_view, 22> history_columns = {
    "t_s",          "north_m",       "east_m",  "altitude_m",  "velocity_m_s",
    "alpha_deg",    "beta_deg",      "phi_deg", "theta_deg",   "psi_deg",
    "p_rad_s",      "q_rad_s",       "r_rad_s", "omega_rad_s", "omega_filtered_rad_s",
    "omega_b_2v",   "de_deg",        "da_deg",  "dr_deg",      "load_factor",
    "outside_data", "outside_tables"};
inline constexpr std::size_t legacy_history_width = 20;

using HistoryRow = std::array<double, history_columns.size()>;

HistoryRow row_of(const analysis::TimeHistoryRow& r);
std::vector<HistoryRow> rows_of(const analysis::TimeHistory& h);
std::vector<std::uint8_t> pack_history(const std::vector<HistoryRow>& rows);
// Throws std::invalid_argument when the bytes are not `rows` whole rows (of today's
// width or the legacy one).
std::vector<HistoryRow> unpack_history(std::span<const std::uint8_t> bytes, std::int64_t rows);

// CSV with a header line; JSON as {"columns": [...], "rows": [[...], ...]}; a piece
// (some tens of kB) at a time, so that the text of a long history is never whole in
// memory.
class HistoryWriter {
 public:
  // `tables`: the envelope's table names, bit i of outside_tables naming tables[i].
  HistoryWriter(std::vector<HistoryRow> rows, bool csv, std::vector<std::string> tables);
  // Appends the next piece; false once the last is given.
  bool next(std::string& out);

 private:
  void append_tables(std::string& out, double mask) const;

  std::vector<HistoryRow> rows_;
  bool csv_;
  std::vector<std::string> tables_;
  bool begun_ = false;
  std::size_t next_row_ = 0;
};

analysis::SpinTrace spin_trace_of(const std::vector<HistoryRow>& rows);

}  // namespace rotary::simulations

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

inline constexpr std::array<std::string_view, 20> history_columns = {
    "t_s",        "north_m",  "east_m",  "altitude_m",  "velocity_m_s",
    "alpha_deg",  "beta_deg", "phi_deg", "theta_deg",   "psi_deg",
    "p_rad_s",    "q_rad_s",  "r_rad_s", "omega_rad_s", "omega_filtered_rad_s",
    "omega_b_2v", "de_deg",   "da_deg",  "dr_deg",      "load_factor"};

using HistoryRow = std::array<double, history_columns.size()>;

HistoryRow row_of(const analysis::TimeHistoryRow& r);
std::vector<HistoryRow> rows_of(const analysis::TimeHistory& h);
std::vector<std::uint8_t> pack_history(const std::vector<HistoryRow>& rows);
// Throws std::invalid_argument when the bytes are not `rows` whole rows.
std::vector<HistoryRow> unpack_history(std::span<const std::uint8_t> bytes, std::int64_t rows);

// CSV with a header line; JSON as {"columns": [...], "rows": [[...], ...]}; a piece
// (some tens of kB) at a time, so that the text of a long history is never whole in
// memory.
class HistoryWriter {
 public:
  HistoryWriter(std::vector<HistoryRow> rows, bool csv);
  // Appends the next piece; false once the last is given.
  bool next(std::string& out);

 private:
  std::vector<HistoryRow> rows_;
  bool csv_;
  bool begun_ = false;
  std::size_t next_row_ = 0;
};

analysis::SpinTrace spin_trace_of(const std::vector<HistoryRow>& rows);

}  // namespace rotary::simulations

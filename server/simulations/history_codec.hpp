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
#include "analysis/trainer/trainer_flight.hpp"

namespace rotary::simulations {

// outside_data: 1 where the row is outside any table of the aerodynamic data, 0
// inside. outside_tables: stored as the row's table bit set (exact in a double),
// exported as the names of those tables, ';'-separated, in the order of the
// metrics' envelope.tables. Histories stored before issue 14 have neither: read
// back, both are empty (unknown).
//
// A trainer flight (issue 16) has five columns more: its phase (stored as the
// TrainerPhase's number, exported as its name), the AOA indicator in units,
// indicated airspeed in kt, altitude in ft and the turn needle (−1 … 1). A 6-DOF
// history is stored and exported without them.
inline constexpr std::array<std::string_view, 27> history_columns = {
    "t_s",          "north_m",        "east_m",  "altitude_m",  "velocity_m_s",
    "alpha_deg",    "beta_deg",       "phi_deg", "theta_deg",   "psi_deg",
    "p_rad_s",      "q_rad_s",        "r_rad_s", "omega_rad_s", "omega_filtered_rad_s",
    "omega_b_2v",   "de_deg",         "da_deg",  "dr_deg",      "load_factor",
    "outside_data", "outside_tables", "phase",   "aoa_units",   "ias_kt",
    "altitude_ft",  "turn_needle"};
inline constexpr std::size_t sixdof_history_width = 22;
inline constexpr std::size_t legacy_history_width = 20;
inline constexpr std::size_t phase_column = 22;

using HistoryRow = std::array<double, history_columns.size()>;

HistoryRow row_of(const analysis::TimeHistoryRow& r);
HistoryRow row_of(const analysis::TrainerRow& r);
std::vector<HistoryRow> rows_of(const analysis::TrainerFlight& f);
// Whether the rows are a trainer's (their phase column is set).
bool is_trainer_history(const std::vector<HistoryRow>& rows);
std::vector<HistoryRow> rows_of(const analysis::TimeHistory& h);
std::vector<std::uint8_t> pack_history(const std::vector<HistoryRow>& rows);
// Packed 27 wide for a trainer's rows, 22 for a 6-DOF's. Throws std::invalid_argument
// when the bytes are not `rows` whole rows of one of the widths (27, 22, legacy 20).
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
  void append_phase(std::string& out, double phase) const;

  std::vector<HistoryRow> rows_;
  bool csv_;
  std::vector<std::string> tables_;
  std::size_t width_ = sixdof_history_width;
  bool begun_ = false;
  std::size_t next_row_ = 0;
};

// The trace the metrics read; of a trainer's rows, from its departure on (as
// analysis::trainer_trace), with its instruments and load factor.
analysis::SpinTrace spin_trace_of(const std::vector<HistoryRow>& rows);

}  // namespace rotary::simulations

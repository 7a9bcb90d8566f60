#include "server/simulations/history_codec.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "analysis/text/number_text.hpp"

namespace rotary::simulations {

// Stored as the machine's doubles: the database is not meant to move between
// machines of different byte order, and every machine Rotary runs on is little-endian.
static_assert(std::endian::native == std::endian::little, "history blobs are little-endian doubles");

HistoryRow row_of(const analysis::TimeHistoryRow& r) {
  return {r.t_s,        r.north_m,         r.east_m,          r.altitude_m,      r.velocity_m_s,
          r.alpha_deg,  r.beta_deg,        r.phi_deg,         r.theta_deg,       r.psi_deg,
          r.p_rad_s,    r.q_rad_s,         r.r_rad_s,         r.omega_rad_s,     r.omega_filtered_rad_s,
          r.omega_b_2v, r.controls.de_deg, r.controls.da_deg, r.controls.dr_deg, r.load_factor};
}

std::vector<HistoryRow> rows_of(const analysis::TimeHistory& h) {
  std::vector<HistoryRow> out;
  out.reserve(h.rows.size());
  for (const auto& r : h.rows) out.push_back(row_of(r));
  return out;
}

std::vector<std::uint8_t> pack_history(const std::vector<HistoryRow>& rows) {
  std::vector<std::uint8_t> out(rows.size() * sizeof(HistoryRow));
  if (!rows.empty()) std::memcpy(out.data(), rows.data(), out.size());
  return out;
}

std::vector<HistoryRow> unpack_history(std::span<const std::uint8_t> bytes, std::int64_t rows) {
  if (rows < 0 || bytes.size() != static_cast<std::size_t>(rows) * sizeof(HistoryRow)) {
    throw std::invalid_argument("a stored history of " + std::to_string(bytes.size()) + " bytes is not " +
                                std::to_string(rows) + " rows");
  }
  std::vector<HistoryRow> out(static_cast<std::size_t>(rows));
  if (!out.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

namespace {

// A value the integration could not give (a derived column at a singular point) is
// left empty in CSV and null in JSON: never text that does not read as a number.
void append_value(std::string& out, double v, const char* missing) {
  if (std::isfinite(v)) {
    analysis::append_shortest(out, v);
  } else {
    out += missing;
  }
}

}  // namespace

HistoryWriter::HistoryWriter(std::vector<HistoryRow> rows, bool csv) : rows_(std::move(rows)), csv_(csv) {}

bool HistoryWriter::next(std::string& out) {
  if (!begun_) {
    begun_ = true;
    if (!csv_) out += "{\"columns\":[";
    for (std::size_t k = 0; k < history_columns.size(); ++k) {
      if (k > 0) out += ',';
      if (!csv_) out += '"';
      out += history_columns[k];
      if (!csv_) out += '"';
    }
    out += csv_ ? "\n" : "],\"rows\":[";
  }
  const std::size_t limit = out.size() + 64 * 1024;
  for (; next_row_ < rows_.size() && out.size() < limit; ++next_row_) {
    const auto& r = rows_[next_row_];
    if (!csv_) out += next_row_ > 0 ? ",[" : "[";
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (k > 0) out += ',';
      append_value(out, r[k], csv_ ? "" : "null");
    }
    out += csv_ ? "\n" : "]";
  }
  if (next_row_ < rows_.size()) return true;
  if (!csv_) out += "]}";
  return false;
}

analysis::SpinTrace spin_trace_of(const std::vector<HistoryRow>& rows) {
  const auto col = [](std::string_view name) {
    for (std::size_t k = 0; k < history_columns.size(); ++k) {
      if (history_columns[k] == name) return k;
    }
    throw std::logic_error("no history column " + std::string(name));
  };
  const auto take = [&](std::vector<double>& out, std::string_view name) {
    const std::size_t k = col(name);
    out.reserve(rows.size());
    for (const auto& r : rows) out.push_back(r[k]);
  };
  analysis::SpinTrace tr;
  take(tr.t_s, "t_s");
  take(tr.altitude_m, "altitude_m");
  take(tr.velocity_m_s, "velocity_m_s");
  take(tr.alpha_deg, "alpha_deg");
  take(tr.beta_deg, "beta_deg");
  take(tr.phi_deg, "phi_deg");
  take(tr.theta_deg, "theta_deg");
  take(tr.p_rad_s, "p_rad_s");
  take(tr.q_rad_s, "q_rad_s");
  take(tr.r_rad_s, "r_rad_s");
  return tr;
}

}  // namespace rotary::simulations

#include "server/simulations/history_codec.hpp"

#include <boost/json/serialize.hpp>
#include <boost/json/string.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "analysis/text/number_text.hpp"

namespace rotary::simulations {

// Stored as the machine's doubles: the database is not meant to move between
// machines of different byte order, and every machine Rotary runs on is little-endian.
static_assert(std::endian::native == std::endian::little, "history blobs are little-endian doubles");

HistoryRow row_of(const analysis::TimeHistoryRow& r) {
  return {r.t_s,
          r.north_m,
          r.east_m,
          r.altitude_m,
          r.velocity_m_s,
          r.alpha_deg,
          r.beta_deg,
          r.phi_deg,
          r.theta_deg,
          r.psi_deg,
          r.p_rad_s,
          r.q_rad_s,
          r.r_rad_s,
          r.omega_rad_s,
          r.omega_filtered_rad_s,
          r.omega_b_2v,
          r.controls.de_deg,
          r.controls.da_deg,
          r.controls.dr_deg,
          r.load_factor,
          r.outside_tables != 0 ? 1.0 : 0.0,
          static_cast<double>(r.outside_tables)};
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
  const auto n = static_cast<std::size_t>(std::max<std::int64_t>(rows, 0));
  const std::size_t legacy_row_bytes = legacy_history_width * sizeof(double);
  const bool current = bytes.size() == n * sizeof(HistoryRow);
  if (rows < 0 || (!current && bytes.size() != n * legacy_row_bytes)) {
    throw std::invalid_argument("a stored history of " + std::to_string(bytes.size()) + " bytes is not " +
                                std::to_string(rows) + " rows");
  }
  std::vector<HistoryRow> out(n);
  if (current) {
    if (!out.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
    return out;
  }
  // Stored before the envelope was tracked: whether it left its data is unknown.
  for (std::size_t i = 0; i < n; ++i) {
    out[i].fill(std::numeric_limits<double>::quiet_NaN());
    std::memcpy(out[i].data(), bytes.data() + i * legacy_row_bytes, legacy_row_bytes);
  }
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

constexpr std::size_t outside_tables_column = history_columns.size() - 1;

// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
void append_csv_field(std::string& out, const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) {
    out += text;
    return;
  }
  out += '"';
  for (const char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
}

}  // namespace

HistoryWriter::HistoryWriter(std::vector<HistoryRow> rows, bool csv, std::vector<std::string> tables)
    : rows_(std::move(rows)), csv_(csv), tables_(std::move(tables)) {}

void HistoryWriter::append_tables(std::string& out, double mask) const {
  if (!std::isfinite(mask)) {
    out += csv_ ? "" : "null";
    return;
  }
  const auto bits = static_cast<std::uint32_t>(mask);
  std::string names;
  for (std::size_t i = 0; i < tables_.size() && i < 32; ++i) {
    if ((bits & (1U << i)) == 0) continue;
    if (!names.empty()) names += ';';
    names += tables_[i];
  }
  if (csv_) {
    append_csv_field(out, names);
  } else {
    out += boost::json::serialize(boost::json::string(names));
  }
}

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
      if (k == outside_tables_column) {
        append_tables(out, r[k]);
      } else {
        append_value(out, r[k], csv_ ? "" : "null");
      }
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
  // Unknown (a legacy history) counts as inside: nothing is claimed either way.
  const std::size_t outside = col("outside_data");
  if (std::any_of(rows.begin(), rows.end(), [&](const HistoryRow& r) { return r[outside] == 1.0; })) {
    tr.outside_data.reserve(rows.size());
    for (const auto& r : rows) tr.outside_data.push_back(r[outside] == 1.0 ? 1 : 0);
  }
  return tr;
}

}  // namespace rotary::simulations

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

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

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
          static_cast<double>(r.outside_tables),
          nan,
          nan,
          nan,
          nan,
          nan};
}

HistoryRow row_of(const analysis::TrainerRow& r) {
  HistoryRow out = row_of(r.row);
  out[phase_column] = static_cast<double>(r.phase);
  out[phase_column + 1] = r.aoa_units;
  out[phase_column + 2] = r.ias_kt;
  out[phase_column + 3] = r.altitude_ft;
  out[phase_column + 4] = r.turn_needle;
  return out;
}

std::vector<HistoryRow> rows_of(const analysis::TrainerFlight& f) {
  std::vector<HistoryRow> out;
  out.reserve(f.rows.size());
  for (const auto& r : f.rows) out.push_back(row_of(r));
  return out;
}

bool is_trainer_history(const std::vector<HistoryRow>& rows) {
  return !rows.empty() && std::isfinite(rows.front()[phase_column]);
}

std::vector<HistoryRow> rows_of(const analysis::TimeHistory& h) {
  std::vector<HistoryRow> out;
  out.reserve(h.rows.size());
  for (const auto& r : h.rows) out.push_back(row_of(r));
  return out;
}

std::vector<std::uint8_t> pack_history(const std::vector<HistoryRow>& rows) {
  const std::size_t width = is_trainer_history(rows) ? history_columns.size() : sixdof_history_width;
  const std::size_t row_bytes = width * sizeof(double);
  std::vector<std::uint8_t> out(rows.size() * row_bytes);
  for (std::size_t i = 0; i < rows.size(); ++i) std::memcpy(out.data() + i * row_bytes, rows[i].data(), row_bytes);
  return out;
}

std::vector<HistoryRow> unpack_history(std::span<const std::uint8_t> bytes, std::int64_t rows) {
  const auto n = static_cast<std::size_t>(std::max<std::int64_t>(rows, 0));
  std::size_t width = 0;
  for (const std::size_t w : {history_columns.size(), sixdof_history_width, legacy_history_width}) {
    if (rows >= 0 && bytes.size() == n * w * sizeof(double)) width = w;
  }
  if (width == 0 || (n == 0 && !bytes.empty())) {
    throw std::invalid_argument("a stored history of " + std::to_string(bytes.size()) + " bytes is not " +
                                std::to_string(rows) + " rows");
  }
  // Narrower rows leave the columns they lack unknown: a legacy history's envelope,
  // a 6-DOF's trainer columns.
  std::vector<HistoryRow> out(n);
  const std::size_t row_bytes = width * sizeof(double);
  for (std::size_t i = 0; i < n; ++i) {
    out[i].fill(nan);
    std::memcpy(out[i].data(), bytes.data() + i * row_bytes, row_bytes);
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

constexpr std::size_t outside_tables_column = sixdof_history_width - 1;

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
    : rows_(std::move(rows)),
      csv_(csv),
      tables_(std::move(tables)),
      width_(is_trainer_history(rows_) ? history_columns.size() : sixdof_history_width) {}

void HistoryWriter::append_phase(std::string& out, double phase) const {
  const auto name = std::isfinite(phase)
                        ? analysis::trainer_phase_name(static_cast<analysis::TrainerPhase>(static_cast<int>(phase)))
                        : std::string_view();
  if (csv_) {
    out += name;
  } else {
    out += '"';
    out += name;
    out += '"';
  }
}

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
    for (std::size_t k = 0; k < width_; ++k) {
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
    for (std::size_t k = 0; k < width_; ++k) {
      if (k > 0) out += ',';
      if (k == phase_column) {
        append_phase(out, r[k]);
      } else if (k == outside_tables_column) {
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
  // A trainer's metrics begin at its departure (the first row in its entry phase).
  std::size_t first = 0;
  if (is_trainer_history(rows)) {
    const auto entry = static_cast<double>(analysis::TrainerPhase::entry);
    while (first < rows.size() && rows[first][phase_column] != entry) ++first;
    if (first == rows.size()) first = 0;  // no departure: the whole flight
  }
  const auto take = [&](std::vector<double>& out, std::string_view name) {
    const std::size_t k = col(name);
    out.reserve(rows.size() - first);
    for (std::size_t i = first; i < rows.size(); ++i) out.push_back(rows[i][k]);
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
  if (std::any_of(rows.begin() + static_cast<std::ptrdiff_t>(first), rows.end(),
                  [&](const HistoryRow& r) { return r[outside] == 1.0; })) {
    tr.outside_data.reserve(rows.size() - first);
    for (std::size_t i = first; i < rows.size(); ++i) tr.outside_data.push_back(rows[i][outside] == 1.0 ? 1 : 0);
  }
  if (is_trainer_history(rows)) {
    take(tr.aoa_units, "aoa_units");
    take(tr.ias_kt, "ias_kt");
    take(tr.turn_needle, "turn_needle");
    take(tr.load_factor, "load_factor");
  }
  return tr;
}

}  // namespace rotary::simulations

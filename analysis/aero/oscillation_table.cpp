#include "analysis/aero/oscillation_table.hpp"

#include <array>
#include <vector>

#include "analysis/text/csv_reader.hpp"

namespace rotary::analysis {
namespace {

// The header is read again here so that its faults can be named by column; the
// grid itself is parse_grid_csv's.
std::vector<std::string> header_of(std::string_view csv, const std::string& name) {
  CsvReader reader(csv);
  CsvRecord rec;
  if (!reader.next(rec)) throw GridError(name + ": empty table", 1);
  if (rec.fields.size() < 3) {
    throw GridError(name + ": the header needs alpha_deg, a rate (p_hat, q_hat or r_hat) and at least one increment",
                    rec.line);
  }
  if (rec.fields[0] != "alpha_deg") {
    throw GridError(name + ": column 1 must be alpha_deg, not '" + rec.fields[0] + "'", rec.line, 1);
  }
  if (rec.fields[1] != "p_hat" && rec.fields[1] != "q_hat" && rec.fields[1] != "r_hat") {
    throw GridError(name + ": column 2 must be p_hat, q_hat or r_hat, not '" + rec.fields[1] + "'", rec.line, 2);
  }
  static const std::array<const char*, 6> increments{"dCX", "dCY", "dCZ", "dCl", "dCm", "dCn"};
  for (std::size_t i = 2; i < rec.fields.size(); ++i) {
    bool known = false;
    for (const char* n : increments) known = known || rec.fields[i] == n;
    if (!known) {
      throw GridError(name + ": column " + std::to_string(i + 1) + " must be one of dCX dCY dCZ dCl dCm dCn, not '" +
                          rec.fields[i] + "'",
                      rec.line, static_cast<int>(i + 1));
    }
    for (std::size_t j = 2; j < i; ++j) {
      if (rec.fields[j] == rec.fields[i]) {
        throw GridError(name + ": column " + std::to_string(i + 1) + " repeats " + rec.fields[i], rec.line,
                        static_cast<int>(i + 1));
      }
    }
  }
  return rec.fields;
}

}  // namespace

OscillationTable parse_oscillation_table(std::string_view csv, const std::string& name) {
  const auto header = header_of(csv, name);
  OscillationTable out{parse_buildup_term(csv, 2, name), FlowVariable::p_hat, header[1],
                       std::vector<std::string>(header.begin() + 2, header.end())};
  out.rate = out.term.axes.at(1);
  const auto& rates = out.term.table.axis(1);
  if (!(rates.front() <= 0.0 && rates.back() >= 0.0)) {
    throw GridError(name + ": the " + header[1] + " values run from " + std::to_string(rates.front()) + " to " +
                    std::to_string(rates.back()) +
                    "; a forced oscillation is about zero rate, so they must include it");
  }
  return out;
}

BuildupTerm without_zero_rate_offset(BuildupTerm t) {
  const std::vector<double>& alphas = t.table.axis(0);
  const std::vector<double>& rates = t.table.axis(1);
  const std::size_t n_out = t.table.outputs();
  std::vector<double> values;
  values.reserve(alphas.size() * rates.size() * n_out);
  std::vector<double> at(n_out), at_zero(n_out);
  for (const double a : alphas) {
    const std::array<double, 2> zero{a, 0.0};
    t.table.evaluate(zero, at_zero);
    for (const double w : rates) {
      const std::array<double, 2> x{a, w};
      t.table.evaluate(x, at);
      for (std::size_t k = 0; k < n_out; ++k) values.push_back(at[k] - at_zero[k]);
    }
  }
  t.table = GridTable({alphas, rates}, n_out, std::move(values));
  return t;
}

}  // namespace rotary::analysis

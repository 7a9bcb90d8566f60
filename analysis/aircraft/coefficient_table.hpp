#pragma once
// The coefficient-table CSV of docs/DESIGN.md: one row per test point, header names exact,
// column order free. Required: alpha_deg beta_deg omega_b_2v CY Cl Cm Cn and either
// CX CZ or CL CD (both pairs allowed, then they must agree). Optional: config,
// de_deg da_deg dr_deg (default 0) and the uncertainty columns u_CX … u_Cn (all six or
// none; standard uncertainty, 1σ, same units as the coefficient).
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

// Where and why a table was refused. A syntax error is text that is not the format
// (HTTP 400); a value error is well-formed text with an impossible value (HTTP 422).
class TableError : public std::runtime_error {
 public:
  enum class Kind { syntax, value };
  TableError(Kind kind, int line, int column, std::string field, const std::string& message);
  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  Kind kind_;
  int line_;
  int column_;
  std::string field_;
};

struct TableRow {
  int line = 0;
  std::string config;  // empty when the table has no config column
  TestPoint point;
};

struct CoefficientTable {
  std::vector<TableRow> rows;
  bool has_config_column = false;
  bool has_uncertainty = false;
};

// Throws TableError naming line, column and field of the first problem.
CoefficientTable parse_coefficient_table(std::string_view csv);

// Writing: a header line, then one line per point, with every column the parser
// reads (shortest round-trip numbers, so reading the output gives the same doubles).
// One field, quoted when the reader would not give it back as it is.
void append_csv_field(std::string& out, std::string_view text);
void append_table_header(std::string& out, bool with_uncertainty);
void append_table_row(std::string& out, std::string_view config, const TestPoint& p, bool with_uncertainty);

}  // namespace rotary::analysis

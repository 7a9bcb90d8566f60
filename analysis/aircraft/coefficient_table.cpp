#include "analysis/aircraft/coefficient_table.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "analysis/aircraft/units.hpp"
#include "analysis/aircraft/validation.hpp"
#include "analysis/text/csv_reader.hpp"
#include "analysis/text/number_text.hpp"

namespace rotary::analysis {
namespace {

enum Col : std::size_t {
  c_config,
  c_alpha,
  c_beta,
  c_omega,
  c_de,
  c_da,
  c_dr,
  c_cx,
  c_cy,
  c_cz,
  c_cl,
  c_cm,
  c_cn,
  c_lift,
  c_drag,
  c_ucx,
  c_ucy,
  c_ucz,
  c_ucl,
  c_ucm,
  c_ucn,
  col_count
};

constexpr std::array<std::string_view, col_count> col_names = {
    "config", "alpha_deg", "beta_deg", "omega_b_2v", "de_deg", "da_deg", "dr_deg", "CX",   "CY",   "CZ",  "Cl",
    "Cm",     "Cn",        "CL",       "CD",         "u_CX",   "u_CY",   "u_CZ",   "u_Cl", "u_Cm", "u_Cn"};

// Half a unit in the 6th significant digit, relative: the precision of a table printed
// with 6 significant digits (the GTM tables and our exports of measured data).
constexpr double table_rel_precision = 5e-6;

struct Header {
  std::array<int, col_count> index{};  // field index of each column, −1 if absent
  std::size_t field_count = 0;
  bool body_pair = false;  // CX and CZ present
  bool wind_pair = false;  // CL and CD present
  bool uncertainty = false;
};

Header read_header(const CsvRecord& rec) {
  Header h;
  h.index.fill(-1);
  h.field_count = rec.fields.size();
  for (std::size_t i = 0; i < rec.fields.size(); ++i) {
    const int column = static_cast<int>(i) + 1;
    const std::string& name = rec.fields[i];
    std::size_t c = 0;
    while (c < col_count && col_names[c] != name) ++c;
    if (c == col_count) {
      throw TableError(TableError::Kind::syntax, rec.line, column, name,
                       "unknown column '" + name + "' (header names are exact, e.g. alpha_deg, CX, Cl)");
    }
    if (h.index[c] >= 0) {
      throw TableError(TableError::Kind::syntax, rec.line, column, name, "column '" + name + "' appears twice");
    }
    h.index[c] = static_cast<int>(i);
  }
  for (Col c : {c_alpha, c_beta, c_omega, c_cy, c_cl, c_cm, c_cn}) {
    if (h.index[c] < 0) {
      throw TableError(TableError::Kind::syntax, rec.line, 0, std::string(col_names[c]),
                       "required column '" + std::string(col_names[c]) + "' is missing");
    }
  }
  h.body_pair = h.index[c_cx] >= 0 && h.index[c_cz] >= 0;
  h.wind_pair = h.index[c_lift] >= 0 && h.index[c_drag] >= 0;
  // Half a pair would be read by nothing: say so rather than ignore a column.
  for (auto [a, b] : {std::pair{c_cx, c_cz}, std::pair{c_lift, c_drag}}) {
    if ((h.index[a] >= 0) != (h.index[b] >= 0)) {
      const Col present = h.index[a] >= 0 ? a : b;
      const Col absent = h.index[a] >= 0 ? b : a;
      throw TableError(TableError::Kind::syntax, rec.line, h.index[present] + 1, std::string(col_names[present]),
                       "column '" + std::string(col_names[present]) + "' needs its partner '" +
                           std::string(col_names[absent]) + "'");
    }
  }
  if (!h.body_pair && !h.wind_pair) {
    throw TableError(TableError::Kind::syntax, rec.line, 0, "CX",
                     "the table needs either columns CX and CZ or columns CL and CD");
  }
  int uncertainty_columns = 0;
  for (std::size_t c = c_ucx; c <= c_ucn; ++c) uncertainty_columns += h.index[c] >= 0 ? 1 : 0;
  if (uncertainty_columns != 0 && uncertainty_columns != 6) {
    throw TableError(TableError::Kind::syntax, rec.line, 0, "u_CX",
                     "uncertainty columns come as all six of u_CX u_CY u_CZ u_Cl u_Cm u_Cn or none");
  }
  h.uncertainty = uncertainty_columns == 6;
  return h;
}

class RowReader {
 public:
  RowReader(const Header& h, const CsvRecord& rec) : h_(h), rec_(rec) {}

  [[nodiscard]] bool has(Col c) const { return h_.index[c] >= 0; }

  [[nodiscard]] double number(Col c, double fallback = 0.0) const {
    if (!has(c)) return fallback;
    const auto i = static_cast<std::size_t>(h_.index[c]);
    const std::string& text = rec_.fields[i];
    const auto v = parse_double(text);
    if (!v) {
      throw TableError(TableError::Kind::syntax, rec_.line, column(c), std::string(col_names[c]),
                       text.empty() ? "empty value" : "'" + text + "' is not a number");
    }
    return *v;
  }

  [[nodiscard]] const std::string& text(Col c) const { return rec_.fields[static_cast<std::size_t>(h_.index[c])]; }

  [[nodiscard]] int column(Col c) const { return h_.index[c] + 1; }

  // A row of a table with uncertainty columns may leave all of them empty: not measured.
  [[nodiscard]] bool all_empty(Col first, Col last) const {
    for (std::size_t c = first; c <= last; ++c) {
      if (!rec_.fields[static_cast<std::size_t>(h_.index[c])].empty()) return false;
    }
    return true;
  }

  [[noreturn]] void value_error(Col c, const std::string& message) const {
    throw TableError(TableError::Kind::value, rec_.line, column(c), std::string(col_names[c]), message);
  }

 private:
  const Header& h_;
  const CsvRecord& rec_;
};

Col column_of_field(std::string_view field) {
  for (std::size_t c = 0; c < col_count; ++c) {
    if (col_names[c] == field) return static_cast<Col>(c);
  }
  return c_alpha;
}

// Both force pairs given: they must describe the same force to the table's precision.
void check_pair_agreement(const RowReader& r, const TestPoint& p, double cx, double cz) {
  const double a = p.alpha_deg * rad_per_deg;
  const double b = p.beta_deg * rad_per_deg;
  const LiftDrag from_body = lift_drag_from_body(a, b, cx, p.coefficients.cy, cz);
  const double sa = std::abs(std::sin(a));
  const double ca = std::abs(std::cos(a));
  const double sb = std::abs(std::sin(b));
  const double cb = std::abs(std::cos(b));
  // Worst-case propagation of each printed value's rounding through the formulas,
  // with a factor 2 for the doubles' own rounding and a floor for printed zeros.
  const double tol_lift =
      2.0 * table_rel_precision * (sa * std::abs(cx) + ca * std::abs(cz) + std::abs(p.lift_drag.c_lift)) + 1e-9;
  const double tol_drag = 2.0 * table_rel_precision *
                              (ca * cb * std::abs(cx) + sb * std::abs(p.coefficients.cy) + sa * cb * std::abs(cz) +
                               std::abs(p.lift_drag.c_drag)) +
                          1e-9;
  if (std::abs(from_body.c_lift - p.lift_drag.c_lift) > tol_lift) {
    r.value_error(c_lift, "CL " + format_shortest(p.lift_drag.c_lift) + " disagrees with CX, CZ (which give " +
                              format_shortest(from_body.c_lift) + ")");
  }
  if (std::abs(from_body.c_drag - p.lift_drag.c_drag) > tol_drag) {
    r.value_error(c_drag, "CD " + format_shortest(p.lift_drag.c_drag) + " disagrees with CX, CY, CZ (which give " +
                              format_shortest(from_body.c_drag) + ")");
  }
}

TableRow read_row(const Header& h, const CsvRecord& rec) {
  if (rec.fields.size() != h.field_count) {
    throw TableError(
        TableError::Kind::syntax, rec.line, static_cast<int>(rec.fields.size()), "",
        "expected " + std::to_string(h.field_count) + " fields, found " + std::to_string(rec.fields.size()));
  }
  const RowReader r(h, rec);
  TableRow row;
  row.line = rec.line;
  TestPoint& p = row.point;
  if (r.has(c_config)) {
    row.config = r.text(c_config);
    if (row.config.empty()) r.value_error(c_config, "empty configuration name");
  }
  p.alpha_deg = r.number(c_alpha);
  p.beta_deg = r.number(c_beta);
  p.omega_b_2v = r.number(c_omega);
  p.controls = {r.number(c_de), r.number(c_da), r.number(c_dr)};
  p.coefficients.cy = r.number(c_cy);
  p.coefficients.cl = r.number(c_cl);
  p.coefficients.cm = r.number(c_cm);
  p.coefficients.cn = r.number(c_cn);
  if (h.uncertainty && !r.all_empty(c_ucx, c_ucn)) {
    std::array<double, coefficient_count> u{};
    for (std::size_t i = 0; i < coefficient_count; ++i) u[i] = r.number(static_cast<Col>(c_ucx + i));
    p.uncertainty = u;
  }
  double cx = h.body_pair ? r.number(c_cx) : 0.0;
  double cz = h.body_pair ? r.number(c_cz) : 0.0;
  if (h.wind_pair) {
    p.lift_drag = {r.number(c_lift), r.number(c_drag)};
  }
  // Range and finiteness before any trigonometry, so the error names the input.
  p.coefficients.cx = std::isfinite(cx) ? cx : 0.0;
  p.coefficients.cz = std::isfinite(cz) ? cz : 0.0;
  if (!std::isfinite(cx)) r.value_error(c_cx, "must be a finite number");
  if (!std::isfinite(cz)) r.value_error(c_cz, "must be a finite number");
  if (auto problem = check_test_point(p)) r.value_error(column_of_field(problem->field), problem->message);

  const double a = p.alpha_deg * rad_per_deg;
  const double b = p.beta_deg * rad_per_deg;
  if (h.body_pair && h.wind_pair) {
    check_pair_agreement(r, p, cx, cz);
  } else if (h.body_pair) {
    p.lift_drag = lift_drag_from_body(a, b, cx, p.coefficients.cy, cz);
  } else {
    const auto xz = axial_normal_from_lift_drag(a, b, p.lift_drag.c_lift, p.lift_drag.c_drag, p.coefficients.cy);
    if (!xz) r.value_error(c_beta, "CX, CZ cannot be recovered from CL, CD at |beta| = 90 rad_per_deg; give CX and CZ");
    p.coefficients.cx = xz->cx;
    p.coefficients.cz = xz->cz;
  }
  return row;
}

}  // namespace

TableError::TableError(Kind kind, int line, int column, std::string field, const std::string& message)
    : std::runtime_error("line " + std::to_string(line) +
                         (column > 0 ? ", column " + std::to_string(column) : std::string()) +
                         (field.empty() ? std::string() : " (" + field + ")") + ": " + message),
      kind_(kind),
      line_(line),
      column_(column),
      field_(std::move(field)) {}

CoefficientTable parse_coefficient_table(std::string_view csv) {
  CoefficientTable table;
  try {
    CsvReader reader(csv);
    CsvRecord rec;
    if (!reader.next(rec)) throw TableError(TableError::Kind::syntax, 1, 0, "", "no header line");
    const Header header = read_header(rec);
    table.has_config_column = header.index[c_config] >= 0;
    table.has_uncertainty = header.uncertainty;
    while (reader.next(rec)) table.rows.push_back(read_row(header, rec));
    if (table.rows.empty()) throw TableError(TableError::Kind::syntax, rec.line, 0, "", "the table has no data rows");
  } catch (const CsvSyntaxError& e) {
    throw TableError(TableError::Kind::syntax, e.line(), e.column(), "", e.what());
  }
  return table;
}

void append_table_header(std::string& out, bool with_uncertainty) {
  out += "config,alpha_deg,beta_deg,omega_b_2v,de_deg,da_deg,dr_deg,CX,CY,CZ,Cl,Cm,Cn,CL,CD";
  if (with_uncertainty) out += ",u_CX,u_CY,u_CZ,u_Cl,u_Cm,u_Cn";
  out += '\n';
}

void append_csv_field(std::string& out, std::string_view text) {
  // Quote whatever the reader would not give back as it is (it trims unquoted fields).
  const bool quote = text.find_first_of(",\"\n\r#") != std::string_view::npos || text.empty() || text.front() == ' ' ||
                     text.front() == '\t' || text.back() == ' ' || text.back() == '\t';
  if (!quote) {
    out += text;
    return;
  }
  out += '"';
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
}

void append_table_row(std::string& out, std::string_view config, const TestPoint& p, bool with_uncertainty) {
  append_csv_field(out, config);
  const auto& c = p.coefficients;
  for (double v : {p.alpha_deg, p.beta_deg, p.omega_b_2v, p.controls.de_deg, p.controls.da_deg, p.controls.dr_deg, c.cx,
                   c.cy, c.cz, c.cl, c.cm, c.cn, p.lift_drag.c_lift, p.lift_drag.c_drag}) {
    out += ',';
    append_shortest(out, v);
  }
  if (with_uncertainty) {
    for (std::size_t i = 0; i < coefficient_count; ++i) {
      out += ',';
      if (p.uncertainty) append_shortest(out, (*p.uncertainty)[i]);
    }
  }
  out += '\n';
}

}  // namespace rotary::analysis

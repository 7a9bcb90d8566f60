#include "server/store/test_point_columns.hpp"

#include <array>

namespace rotary::store {
namespace {

constexpr std::array<std::string_view, 6> set_point_names{"alpha_deg", "beta_deg", "omega_b_2v",
                                                          "de_deg",    "da_deg",   "dr_deg"};
constexpr std::array<std::string_view, 14> measured_names{"cx",    "cy",       "cz",        "c_roll", "c_pitch",
                                                          "c_yaw", "c_lift",   "c_drag",    "u_cx",   "u_cy",
                                                          "u_cz",  "u_c_roll", "u_c_pitch", "u_c_yaw"};

template <std::size_t N>
void append_names(std::string& out, const std::array<std::string_view, N>& names, std::string_view prefix,
                  std::string_view suffix) {
  for (const auto name : names) {
    if (!out.empty()) out += ", ";
    out.append(prefix).append(name).append(suffix);
  }
}

}  // namespace

std::string test_point_columns(std::string_view prefix) {
  std::string out;
  append_names(out, set_point_names, prefix, "");
  append_names(out, measured_names, prefix, "");
  return out;
}

std::string measured_assignments() {
  std::string out;
  append_names(out, measured_names, "", " = ?");
  return out;
}

void read_test_point(Row& row, analysis::TestPoint& p) {
  p.alpha_deg = row.real();
  p.beta_deg = row.real();
  p.omega_b_2v = row.real();
  p.controls.de_deg = row.real();
  p.controls.da_deg = row.real();
  p.controls.dr_deg = row.real();
  auto& k = p.coefficients;
  for (double* v : {&k.cx, &k.cy, &k.cz, &k.cl, &k.cm, &k.cn, &p.lift_drag.c_lift, &p.lift_drag.c_drag}) {
    *v = row.real();
  }
  if (row.next_is_null()) {
    p.uncertainty.reset();
    for (std::size_t i = 0; i < analysis::coefficient_count; ++i) (void)row.optional_real();
    return;
  }
  std::array<double, analysis::coefficient_count> u{};
  for (auto& v : u) v = row.real();
  p.uncertainty = u;
}

int bind_measured(Statement& st, int first, const analysis::TestPoint& p) {
  const auto& k = p.coefficients;
  int i = first;
  for (const double v : {k.cx, k.cy, k.cz, k.cl, k.cm, k.cn, p.lift_drag.c_lift, p.lift_drag.c_drag}) st.bind(i++, v);
  for (std::size_t c = 0; c < analysis::coefficient_count; ++c) {
    if (p.uncertainty) {
      st.bind(i++, (*p.uncertainty)[c]);
    } else {
      st.bind_null(i++);
    }
  }
  return i;
}

int bind_test_point(Statement& st, int first, const analysis::TestPoint& p) {
  st.bind_all_from(first, p.alpha_deg, p.beta_deg, p.omega_b_2v, p.controls.de_deg, p.controls.da_deg,
                   p.controls.dr_deg);
  return bind_measured(st, first + static_cast<int>(set_point_names.size()), p);
}

}  // namespace rotary::store

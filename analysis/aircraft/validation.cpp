#include "analysis/aircraft/validation.hpp"

#include <cmath>

#include "analysis/text/number_text.hpp"

namespace rotary::analysis {
namespace {

std::optional<FieldProblem> finite(const char* field, double v) {
  if (!std::isfinite(v)) return FieldProblem{field, "must be a finite number"};
  return std::nullopt;
}

std::optional<FieldProblem> positive(const char* field, double v) {
  if (auto p = finite(field, v)) return p;
  if (v <= 0.0) return FieldProblem{field, "must be positive"};
  return std::nullopt;
}

std::optional<FieldProblem> within(const char* field, double v, double lo, double hi) {
  if (auto p = finite(field, v)) return p;
  if (v < lo || v > hi) {
    return FieldProblem{field, "must lie in [" + format_shortest(lo) + ", " + format_shortest(hi) + "]"};
  }
  return std::nullopt;
}

}  // namespace

std::optional<FieldProblem> check_reference(const ReferenceGeometry& ref) {
  if (auto p = positive("span_m", ref.span_m)) return p;
  if (auto p = positive("area_m2", ref.area_m2)) return p;
  if (auto p = positive("chord_m", ref.chord_m)) return p;
  // Fractions of chord well outside the aircraft are a unit mistake (percent for fraction).
  return within("mrc_x_frac_chord", ref.mrc_x_frac_chord, -5.0, 5.0);
}

std::optional<FieldProblem> check_mass_case(const MassCase& mc) {
  if (mc.name.empty()) return FieldProblem{"name", "must not be empty"};
  if (auto p = positive("mass_kg", mc.mass_kg)) return p;
  for (auto [field, v] : {std::pair{"ixx_kg_m2", mc.ixx_kg_m2}, std::pair{"iyy_kg_m2", mc.iyy_kg_m2},
                          std::pair{"izz_kg_m2", mc.izz_kg_m2}}) {
    if (auto p = finite(field, v)) return p;
    if (v < 0.0) return FieldProblem{field, "must not be negative"};
    if (v == 0.0) return FieldProblem{field, "must be positive"};
  }
  if (auto p = finite("ixz_kg_m2", mc.ixz_kg_m2)) return p;
  // A rigid body's principal moments obey the triangle inequality; a tensor that
  // breaks it is a typo, and the 6-DOF would integrate nonsense with it.
  if (mc.ixx_kg_m2 + mc.iyy_kg_m2 < mc.izz_kg_m2) {
    return FieldProblem{"izz_kg_m2", "exceeds ixx_kg_m2 + iyy_kg_m2 (no rigid body has this inertia)"};
  }
  if (mc.iyy_kg_m2 + mc.izz_kg_m2 < mc.ixx_kg_m2) {
    return FieldProblem{"ixx_kg_m2", "exceeds iyy_kg_m2 + izz_kg_m2 (no rigid body has this inertia)"};
  }
  if (mc.ixx_kg_m2 + mc.izz_kg_m2 < mc.iyy_kg_m2) {
    return FieldProblem{"iyy_kg_m2", "exceeds ixx_kg_m2 + izz_kg_m2 (no rigid body has this inertia)"};
  }
  if (mc.ixz_kg_m2 * mc.ixz_kg_m2 >= mc.ixx_kg_m2 * mc.izz_kg_m2) {
    return FieldProblem{"ixz_kg_m2", "too large: the inertia tensor must be positive definite"};
  }
  if (auto p = within("cg_x_frac_chord", mc.cg_x_frac_chord, -5.0, 5.0)) return p;
  return within("altitude_m", mc.altitude_m, min_altitude_m, max_altitude_m);
}

std::optional<FieldProblem> check_controls(const ControlSetting& c) {
  if (auto p = within("de_deg", c.de_deg, -max_abs_control_deg, max_abs_control_deg)) return p;
  if (auto p = within("da_deg", c.da_deg, -max_abs_control_deg, max_abs_control_deg)) return p;
  return within("dr_deg", c.dr_deg, -max_abs_control_deg, max_abs_control_deg);
}

std::optional<FieldProblem> check_test_point(const TestPoint& p) {
  if (auto e = within("alpha_deg", p.alpha_deg, -max_abs_alpha_deg, max_abs_alpha_deg)) return e;
  if (auto e = within("beta_deg", p.beta_deg, -max_abs_beta_deg, max_abs_beta_deg)) return e;
  if (auto e = within("omega_b_2v", p.omega_b_2v, -max_abs_omega_b_2v, max_abs_omega_b_2v)) return e;
  if (auto e = check_controls(p.controls)) return e;
  const auto& c = p.coefficients;
  for (auto [field, v] : {std::pair{"CX", c.cx}, std::pair{"CY", c.cy}, std::pair{"CZ", c.cz}, std::pair{"Cl", c.cl},
                          std::pair{"Cm", c.cm}, std::pair{"Cn", c.cn}, std::pair{"CL", p.lift_drag.c_lift},
                          std::pair{"CD", p.lift_drag.c_drag}}) {
    if (auto e = finite(field, v)) return e;
  }
  if (p.uncertainty) {
    static constexpr const char* names[] = {"u_CX", "u_CY", "u_CZ", "u_Cl", "u_Cm", "u_Cn"};
    for (std::size_t i = 0; i < coefficient_count; ++i) {
      const double u = (*p.uncertainty)[i];
      if (!std::isfinite(u) || u < 0.0) return FieldProblem{names[i], "must be a finite, non-negative number"};
    }
  }
  return std::nullopt;
}

}  // namespace rotary::analysis

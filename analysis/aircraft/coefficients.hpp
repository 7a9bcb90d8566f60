#pragma once
// Aerodynamic coefficients in body axes about the moment reference centre, and the
// wind-axis lift and drag that go with them (docs/DESIGN.md, "Axes and signs").
#include <array>
#include <cstddef>
#include <optional>

namespace rotary::analysis {

// Index order of the six body-axis coefficients wherever they travel as an array.
enum class Coefficient : std::size_t { cx = 0, cy, cz, cl, cm, cn };
inline constexpr std::size_t coefficient_count = 6;

// CX CY CZ are forces over qS; Cl, Cn over qSb; Cm over qSc.
struct BodyCoefficients {
  double cx = 0.0;
  double cy = 0.0;
  double cz = 0.0;
  double cl = 0.0;  // rolling moment
  double cm = 0.0;  // pitching moment
  double cn = 0.0;  // yawing moment

  [[nodiscard]] std::array<double, coefficient_count> as_array() const { return {cx, cy, cz, cl, cm, cn}; }
  static BodyCoefficients from_array(const std::array<double, coefficient_count>& v) {
    return {v[0], v[1], v[2], v[3], v[4], v[5]};
  }
};

struct LiftDrag {
  double c_lift = 0.0;  // CL
  double c_drag = 0.0;  // CD
};

// CL = CX sinα − CZ cosα; CD = −CX cosα cosβ − CY sinβ − CZ sinα cosβ.
LiftDrag lift_drag_from_body(double alpha_rad, double beta_rad, double cx, double cy, double cz);

struct AxialNormal {
  double cx = 0.0;
  double cz = 0.0;
};

// The inverse of lift_drag_from_body for CX, CZ given CL, CD and CY. There is no
// answer at |β| = 90°, where CD no longer depends on CX or CZ.
std::optional<AxialNormal> axial_normal_from_lift_drag(double alpha_rad, double beta_rad, double c_lift, double c_drag,
                                                       double cy);

}  // namespace rotary::analysis

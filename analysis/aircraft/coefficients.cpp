#include "analysis/aircraft/coefficients.hpp"

#include <cmath>

namespace rotary::analysis {

LiftDrag lift_drag_from_body(double alpha_rad, double beta_rad, double cx, double cy, double cz) {
  const double sa = std::sin(alpha_rad);
  const double ca = std::cos(alpha_rad);
  const double sb = std::sin(beta_rad);
  const double cb = std::cos(beta_rad);
  return {cx * sa - cz * ca, -cx * ca * cb - cy * sb - cz * sa * cb};
}

std::optional<AxialNormal> axial_normal_from_lift_drag(double alpha_rad, double beta_rad, double c_lift, double c_drag,
                                                       double cy) {
  const double cb = std::cos(beta_rad);
  // Below this the division amplifies rounding of CD beyond any table's precision.
  constexpr double min_cos_beta = 1e-6;
  if (std::abs(cb) < min_cos_beta) return std::nullopt;
  const double sa = std::sin(alpha_rad);
  const double ca = std::cos(alpha_rad);
  // d = −CX cosα − CZ sinα, the drag with the side-force part removed.
  const double d = (c_drag + cy * std::sin(beta_rad)) / cb;
  return AxialNormal{c_lift * sa - d * ca, -c_lift * ca - d * sa};
}

}  // namespace rotary::analysis

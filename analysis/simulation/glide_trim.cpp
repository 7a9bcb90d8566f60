#include "analysis/simulation/glide_trim.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "analysis/aircraft/units.hpp"
#include "analysis/atmosphere/atmosphere.hpp"

namespace rotary::analysis {
namespace {

constexpr int max_iterations = 50;
constexpr double residual_tolerance = 1e-10;  // of O(1) residuals: far below any table's accuracy
constexpr double fd_step_deg = 1e-5;
constexpr double max_newton_step_deg = 5.0;  // stays near the cell it linearised

struct Residual {
  Eigen::Vector2d r;  // (|F_aero|/W − 1, Cm_cg)
  double c_lift = 0.0;
  double c_drag = 0.0;
};

Residual residual(const GlideTrimInputs& in, double qs_over_weight, double alpha_deg, double de_deg) {
  FlowState f;
  f.alpha_deg = alpha_deg;
  f.controls = {de_deg, in.da_deg, in.dr_deg};
  const BodyCoefficients k = coefficients_about_cg(*in.aero, f, in.reference, in.mass_case);
  const LiftDrag ld = lift_drag_from_body(alpha_deg * rad_per_deg, 0.0, k.cx, k.cy, k.cz);
  Residual out;
  out.r = {qs_over_weight * std::hypot(ld.c_lift, ld.c_drag) - 1.0, k.cm};
  out.c_lift = ld.c_lift;
  out.c_drag = ld.c_drag;
  return out;
}

}  // namespace

std::optional<GlideTrim> trim_glide(const GlideTrimInputs& in) {
  if (!in.aero || !(in.velocity_m_s > 0.0) || !(in.mass_case.mass_kg > 0.0)) return std::nullopt;
  const double rho = in.fixed_density_kg_m3 ? *in.fixed_density_kg_m3 : isa(in.altitude_m).density_kg_m3;
  const double qs_over_weight = 0.5 * rho * in.velocity_m_s * in.velocity_m_s * in.reference.area_m2 /
                                (in.mass_case.mass_kg * standard_gravity_m_s2);
  Eigen::Vector2d x(in.alpha_guess_deg, in.de_guess_deg);
  for (int it = 0; it < max_iterations; ++it) {
    const Residual r = residual(in, qs_over_weight, x[0], x[1]);
    if (r.r.lpNorm<Eigen::Infinity>() < residual_tolerance) {
      const double gamma_rad = -std::atan2(r.c_drag, r.c_lift);
      return GlideTrim{x[0], x[1], gamma_rad * deg_per_rad, x[0] + gamma_rad * deg_per_rad, r.c_lift, r.c_drag, it};
    }
    Eigen::Matrix2d jac;
    jac.col(0) = (residual(in, qs_over_weight, x[0] + fd_step_deg, x[1]).r - r.r) / fd_step_deg;
    jac.col(1) = (residual(in, qs_over_weight, x[0], x[1] + fd_step_deg).r - r.r) / fd_step_deg;
    const Eigen::FullPivLU<Eigen::Matrix2d> lu(jac);
    if (!lu.isInvertible()) return std::nullopt;  // e.g. an elevator with no effect, or held at a table edge
    Eigen::Vector2d step = -lu.solve(r.r);
    const double largest = step.lpNorm<Eigen::Infinity>();
    if (largest > max_newton_step_deg) step *= max_newton_step_deg / largest;
    x += step;
  }
  return std::nullopt;
}

InitialState initial_state_from_trim(const GlideTrim& trim, const GlideTrimInputs& in, double psi_deg) {
  InitialState s;
  s.altitude_m = in.altitude_m;
  s.velocity_m_s = in.velocity_m_s;
  s.alpha_deg = trim.alpha_deg;
  s.theta_deg = trim.theta_deg;
  s.psi_deg = psi_deg;
  return s;
}

}  // namespace rotary::analysis

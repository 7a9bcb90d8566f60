#include "acquisition/balance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace rotary::acquisition {

ModelGeometry default_model_geometry(const analysis::ReferenceGeometry& ref) {
  ModelGeometry g;
  // Spin-tunnel models span a metre or less.
  const double scale = std::min(1.0, 1.0 / ref.span_m);
  g.span_m = ref.span_m * scale;
  g.area_m2 = ref.area_m2 * scale * scale;
  g.chord_m = ref.chord_m * scale;
  g.mrc_x_frac_chord = ref.mrc_x_frac_chord;
  g.balance_centre_m = Vector3(-0.10 * g.chord_m, 0.0, 0.05 * g.chord_m);
  g.mass_kg = 8.0 * g.area_m2;
  g.cg_m = Vector3(0.03 * g.chord_m, 0.0, 0.01 * g.chord_m);
  const double length_m = 4.0 * g.chord_m;
  const double ixx = g.mass_kg * std::pow(0.25 * g.span_m, 2);
  const double iyy = g.mass_kg * std::pow(0.3 * length_m, 2);
  g.inertia_kg_m2 = Eigen::Matrix3d::Zero();
  g.inertia_kg_m2(0, 0) = ixx;
  g.inertia_kg_m2(1, 1) = iyy;
  g.inertia_kg_m2(2, 2) = ixx + iyy;  // a flat airframe
  g.inertia_kg_m2(0, 2) = g.inertia_kg_m2(2, 0) = -0.05 * ixx;
  return g;
}

Vector3 wind_direction(double alpha_deg, double beta_deg) {
  const double a = alpha_deg * std::numbers::pi / 180.0;
  const double b = beta_deg * std::numbers::pi / 180.0;
  return {std::cos(a) * std::cos(b), std::sin(b), std::sin(a) * std::cos(b)};
}

Vector6 balance_loads(const ModelGeometry& g, const LoadInputs& in) {
  const Vector3 d = wind_direction(in.alpha_deg, in.beta_deg);
  const Vector3 omega = in.omega_rad_s * d;
  // Gravity points down the rotation axis, which is the wind direction.
  const Vector3 weight = g.mass_kg * standard_gravity_m_s2 * d;
  const Vector3 accel_cg = omega.cross(omega.cross(g.cg_m));  // steady turn about a fixed axis
  const Vector3 non_aero = weight - g.mass_kg * accel_cg;
  const Vector3 gyro = omega.cross(g.inertia_kg_m2 * omega);
  Vector3 force = non_aero;
  Vector3 moment = (g.cg_m - g.balance_centre_m).cross(non_aero) - gyro;
  if (in.q_pa != 0.0) {
    const auto& c = in.coefficients;
    const double qs = in.q_pa * g.area_m2;
    const Vector3 f_aero(qs * c.cx, qs * c.cy, qs * c.cz);
    const Vector3 m_mrc(qs * g.span_m * c.cl, qs * g.chord_m * c.cm, qs * g.span_m * c.cn);
    force += f_aero;
    moment += m_mrc - g.balance_centre_m.cross(f_aero);
  }
  Vector6 out;
  out << force, moment;
  return out;
}

analysis::BodyCoefficients coefficients_from_loads(const ModelGeometry& g, const Vector6& aero, double q_pa) {
  const Vector3 f = aero.head<3>();
  const Vector3 m_mrc = aero.tail<3>() + g.balance_centre_m.cross(f);
  const double qs = q_pa * g.area_m2;
  return {f.x() / qs,
          f.y() / qs,
          f.z() / qs,
          m_mrc.x() / (qs * g.span_m),
          m_mrc.y() / (qs * g.chord_m),
          m_mrc.z() / (qs * g.span_m)};
}

Vector6 BalanceCalibration::bridges(const Vector6& loads) const {
  return interactions * loads + second_order * loads.cwiseProduct(loads);
}

Vector6 BalanceCalibration::loads(const Vector6& b) const {
  // b = K L + Q L²: L = K⁻¹(b − Q L²), a contraction when Q is small, as a balance's
  // second-order terms are; four passes reach double precision at 1 % nonlinearity.
  const auto lu = interactions.partialPivLu();
  Vector6 l = lu.solve(b);
  if (second_order.isZero()) return l;
  for (int i = 0; i < 6; ++i) l = lu.solve(b - second_order * l.cwiseProduct(l));
  return l;
}

BalanceCalibration default_balance_calibration() {
  BalanceCalibration c;
  const std::array<double, 6> full_scale{150.0, 150.0, 150.0, 15.0, 15.0, 15.0};
  constexpr double full_output_mv_v = 2.0;
  c.interactions = Matrix6::Zero();
  for (int i = 0; i < 6; ++i) {
    const double k = full_output_mv_v / full_scale[static_cast<std::size_t>(i)];
    c.interactions(i, i) = k;
    // A fixed pattern of interactions: each bridge feels a few percent of the others.
    for (int j = 0; j < 6; ++j) {
      if (j == i) continue;
      const double frac = 0.01 * static_cast<double>((3 * i + 5 * j) % 7 - 3);  // −3 % … +3 %
      c.interactions(i, j) = frac * full_output_mv_v / full_scale[static_cast<std::size_t>(j)];
    }
    c.second_order(i, i) = 0.005 * full_output_mv_v / std::pow(full_scale[static_cast<std::size_t>(i)], 2);
  }
  return c;
}

}  // namespace rotary::acquisition

#pragma once
// The physics of a model on a rotary balance in a vertical spin tunnel, and of the
// strain-gauge balance under it. Positions are body axes (x forward, y right, z
// down) relative to the model's moment reference centre (MRC); the arm turns the
// model about the freestream direction, which is vertical and passes through the MRC.
#include <Eigen/Dense>

#include "analysis/aircraft/aircraft.hpp"
#include "analysis/aircraft/coefficients.hpp"

namespace rotary::acquisition {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;  // Fx Fy Fz [N], Mx My Mz [N·m]
using Matrix6 = Eigen::Matrix<double, 6, 6>;

inline constexpr double standard_gravity_m_s2 = 9.80665;

// The wind-tunnel model, apart from the full-scale aircraft it stands for.
struct ModelGeometry {
  double span_m = 0.0;
  double area_m2 = 0.0;
  double chord_m = 0.0;
  double mrc_x_frac_chord = 0.25;
  Vector3 balance_centre_m = Vector3::Zero();  // relative to the MRC
  double mass_kg = 0.0;
  Vector3 cg_m = Vector3::Zero();                           // relative to the MRC
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();  // about the cg, body axes
};

// A plausible model for a tunnel test of an aircraft with this reference geometry,
// when the operator gives none: the aircraft scaled to at most 1 m span, 8 kg per m²
// of wing, inertias of a slender airframe, the balance centre 0.1 c̄ aft and 0.05 c̄
// below the MRC, the cg 0.03 c̄ ahead of it.
ModelGeometry default_model_geometry(const analysis::ReferenceGeometry& ref);

// The freestream direction in body axes, (cosα cosβ, sinβ, sinα cosβ): the model's
// velocity through the air, which in a vertical tunnel is straight down.
Vector3 wind_direction(double alpha_deg, double beta_deg);

struct LoadInputs {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_rad_s = 0.0;                 // arm rate, positive for a right (clockwise from above) spin
  double q_pa = 0.0;                        // 0 for wind off
  analysis::BodyCoefficients coefficients;  // about the MRC (ignored when q is 0)
};

// What the balance carries, at its centre and in body axes: aerodynamic loads moved
// from the MRC, the weight, and the inertial loads of the turning model (centrifugal
// from the cg's circle, gyroscopic ω × Iω).
Vector6 balance_loads(const ModelGeometry& g, const LoadInputs& in);

// Aerodynamic loads at the balance centre → coefficients about the MRC.
analysis::BodyCoefficients coefficients_from_loads(const ModelGeometry& g, const Vector6& aero_at_balance, double q_pa);

// A six-component balance: bridge outputs b = K L + Q (L∘L) in mV/V for loads L.
// The calibration inverts it, iterating on the second-order terms.
struct BalanceCalibration {
  Matrix6 interactions = Matrix6::Identity();  // K [mV/V per N or N·m]
  Matrix6 second_order = Matrix6::Zero();      // Q [mV/V per (N or N·m)²]

  [[nodiscard]] Vector6 bridges(const Vector6& loads) const;
  // Loads for bridge outputs already relative to the unloaded zero.
  [[nodiscard]] Vector6 loads(const Vector6& bridges_mv_v) const;
};

// The balance of the simulated rig: ±2 mV/V at 150 N and 15 N·m, a few percent of
// interaction between components, 0.5 % second-order nonlinearity at full scale.
BalanceCalibration default_balance_calibration();

}  // namespace rotary::acquisition

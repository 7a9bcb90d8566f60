#pragma once
// What the numerics need to know about an aircraft: its reference geometry, a mass
// case, a control setting and a measured test point. Plain values, SI units.
#include <array>
#include <compare>
#include <optional>
#include <string>

#include "analysis/aircraft/coefficients.hpp"

namespace rotary::analysis {

struct ReferenceGeometry {
  double span_m = 0.0;
  double area_m2 = 0.0;
  double chord_m = 0.0;           // mean aerodynamic chord
  double mrc_x_frac_chord = 0.0;  // moment reference centre, fraction of chord aft of LE
};

struct MassCase {
  std::string name;
  double mass_kg = 0.0;
  double ixx_kg_m2 = 0.0;
  double iyy_kg_m2 = 0.0;
  double izz_kg_m2 = 0.0;
  double ixz_kg_m2 = 0.0;
  double cg_x_frac_chord = 0.0;
  double altitude_m = 0.0;
};

// δe trailing edge down +, δa right aileron trailing edge down +, δr trailing edge left +.
struct ControlSetting {
  double de_deg = 0.0;
  double da_deg = 0.0;
  double dr_deg = 0.0;

  friend auto operator<=>(const ControlSetting&, const ControlSetting&) = default;
};

struct TestPoint {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_b_2v = 0.0;  // Ωb/2V, positive for a right spin
  ControlSetting controls;
  BodyCoefficients coefficients;
  LiftDrag lift_drag;
  // Standard uncertainty (1σ) of CX…Cn in the order of Coefficient, when measured.
  std::optional<std::array<double, coefficient_count>> uncertainty;
};

}  // namespace rotary::analysis

#pragma once
// A wings-level trim to start 6-DOF runs from (stall and spin entries). With no
// thrust the only steady wings-level flight is a glide, so that is what is solved:
// at a given airspeed and altitude, α and δe such that the aerodynamic force
// balances the weight and the pitching moment about the cg is zero; the glide angle
// γ = −atan(CD/CL) follows. The load factor is cos γ, within a fraction of a percent
// of 1 g at a transport's L/D. β = 0, no rates, δa and δr as given.
#include <optional>

#include "analysis/simulation/sixdof.hpp"

namespace rotary::analysis {

struct GlideTrimInputs {
  ReferenceGeometry reference;
  MassCase mass_case;
  AeroModelPtr aero;
  double velocity_m_s = 0.0;
  double altitude_m = 0.0;
  std::optional<double> fixed_density_kg_m3;  // as SixDofParameters
  double da_deg = 0.0;
  double dr_deg = 0.0;
  double alpha_guess_deg = 5.0;
  double de_guess_deg = 0.0;
};

struct GlideTrim {
  double alpha_deg = 0.0;
  double de_deg = 0.0;
  double gamma_deg = 0.0;  // flight path, negative descending
  double theta_deg = 0.0;  // α + γ
  double c_lift = 0.0;
  double c_drag = 0.0;
  int iterations = 0;
};

// Newton's method on the two residuals with a finite-difference Jacobian (the
// tables are piecewise linear, so the Jacobian is constant within a grid cell and
// Newton finishes in a few steps once in the right cell). Empty if it does not
// converge (no trim at that speed inside the tables, e.g. below the stall speed).
std::optional<GlideTrim> trim_glide(const GlideTrimInputs& in);

// The trim as a 6-DOF start: wings level, heading ψ, no rates.
InitialState initial_state_from_trim(const GlideTrim& trim, const GlideTrimInputs& in, double psi_deg = 0.0);

}  // namespace rotary::analysis

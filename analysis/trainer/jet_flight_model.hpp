#pragma once
// Normal flight for a trainer without aerodynamic data (the TA-4J): a small
// analytic model of a jet at idle — point-mass flight path (V, γ, ψ) with a pitch
// degree of freedom (α, q) and a first-order roll response. Enough for what the
// trainer flies on it (issue 16): a 1 g wings-level deceleration to the stall and a
// dive pull-out. Its coefficients are not the TA-4J's (none are public): they are
// chosen to give the stall AOA, the stall speed and the deceleration the paper's
// Appendix describes, and stated in data/trainers/README.md.
//
//   CL(α) = CLα(α − α0), capped at CLmax, falling 0.02/deg beyond α_stall
//   CD    = CD0 + k·CL² + 1.2·(sin α − sin α_stall)²  (past the stall)
//   Cm    = Cm0 + Cmα·α + Cmq·qc/2V + Cmδe·δe
//   V̇ = (T cos α − D)/m − g sin γ
//   γ̇ = (L + T sin α) cos φ/(mV) − g cos γ/V
//   ψ̇ = (L + T sin α) sin φ/(mV cos γ)
//   α̇ = q − ((L + T sin α)/(mV) − g cos γ cos φ/V),   q̇ = q̄ S c Cm / Iyy
//   ṗ = (p_max·lateral − p)/τ_p,   φ̇ = p,   ḣ = V sin γ
// θ (displayed) = γ + α cos φ; T = idle thrust · ρ/ρ₀; IAS = TAS·√(ρ/ρ₀) (no
// compressibility: an error under 3 % below 250 KIAS at these altitudes).
#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

struct JetAeroParameters;

struct JetFlightState {
  double v_m_s = 0.0;
  double gamma_rad = 0.0;
  double alpha_rad = 0.0;
  double q_rad_s = 0.0;
  double phi_rad = 0.0;
  double p_rad_s = 0.0;
  double psi_rad = 0.0;
  double altitude_m = 0.0;
  double north_m = 0.0;
  double east_m = 0.0;
};

struct JetFlightInputs {
  const JetAeroParameters* aero = nullptr;
  ReferenceGeometry reference;
  double mass_kg = 0.0;
  double iyy_kg_m2 = 0.0;
};

struct JetForces {
  double lift_n = 0.0, drag_n = 0.0, thrust_n = 0.0, moment_n_m = 0.0;
  double load_factor = 0.0;
};

double jet_lift_coefficient(const JetAeroParameters& a, double alpha_deg);
JetForces jet_forces(const JetFlightInputs& in, const JetFlightState& s, double de_deg);

// One step of Δt (the midpoint rule): the elevator and the lateral stick (−1 … 1) held over it.
void step_jet(const JetFlightInputs& in, JetFlightState& s, double de_deg, double lateral, double dt_s);

// Level 1 g wings-level flight at a true airspeed: α for L = W and the elevator for
// Cm = 0. False when the lift needed is beyond CLmax.
bool trim_jet_level(const JetFlightInputs& in, double v_m_s, double altitude_m, double& alpha_deg, double& de_deg);

}  // namespace rotary::analysis

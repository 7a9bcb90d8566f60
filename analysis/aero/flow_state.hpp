#pragma once
// The flow state an aerodynamic model is asked about: what a rotary balance sets
// (α, β, Ω̄, controls) and what forced-oscillation data add (oscillatory rates).
#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

struct FlowState {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_b_2v = 0.0;  // steady rotation about the velocity vector (rotary balance)
  ControlSetting controls;
  double stab_deg = 0.0;  // horizontal stabilizer setting, where the model has one
  // Oscillatory rates for forced-oscillation data: p_osc b/2V, q_osc c/2V, r_osc b/2V.
  double p_hat = 0.0;
  double q_hat = 0.0;
  double r_hat = 0.0;
};

}  // namespace rotary::analysis

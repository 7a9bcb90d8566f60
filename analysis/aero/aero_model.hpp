#pragma once
// Aerodynamic models: whatever gives body-axis coefficients about the MRC for a flow
// state. The rig uses one as its truth, the 6-DOF as its aerodynamics.
#include <memory>

#include "analysis/aircraft/aircraft.hpp"
#include "analysis/aircraft/coefficients.hpp"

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

class AeroModel {
 public:
  AeroModel() = default;
  AeroModel(const AeroModel&) = delete;
  AeroModel& operator=(const AeroModel&) = delete;
  virtual ~AeroModel() = default;
  [[nodiscard]] virtual BodyCoefficients coefficients(const FlowState& s) const = 0;
};

using AeroModelPtr = std::shared_ptr<const AeroModel>;

}  // namespace rotary::analysis

#pragma once
// Aerodynamic models: whatever gives body-axis coefficients about the MRC for a flow
// state. The rig uses one as its truth, the 6-DOF as its aerodynamics.
#include <memory>
#include <vector>

#include "analysis/aero/aero_envelope.hpp"
#include "analysis/aero/flow_state.hpp"
#include "analysis/aircraft/coefficients.hpp"

namespace rotary::analysis {

class AeroModel {
 public:
  AeroModel() = default;
  AeroModel(const AeroModel&) = delete;
  AeroModel& operator=(const AeroModel&) = delete;
  virtual ~AeroModel() = default;
  [[nodiscard]] virtual BodyCoefficients coefficients(const FlowState& s) const = 0;
  // The tables the coefficients come from and the ranges they were tested over.
  // Empty for a model that is a formula over every flow state (nothing to leave).
  [[nodiscard]] virtual std::vector<TableEnvelope> envelope() const { return {}; }
};

using AeroModelPtr = std::shared_ptr<const AeroModel>;

}  // namespace rotary::analysis

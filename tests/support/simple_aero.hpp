#pragma once
// Aerodynamic models with answers in closed form, for the 6-DOF's tests: none at
// all, or drag only (CL = 0, no moments), each optionally declaring an envelope.
#include <cmath>
#include <utility>
#include <vector>

#include "analysis/aero/aero_model.hpp"
#include "analysis/aircraft/units.hpp"

namespace rotary::test {

class ZeroAero final : public analysis::AeroModel {
 public:
  explicit ZeroAero(std::vector<analysis::TableEnvelope> envelope = {}) : envelope_(std::move(envelope)) {}
  [[nodiscard]] analysis::BodyCoefficients coefficients(const analysis::FlowState&) const override { return {}; }
  [[nodiscard]] std::vector<analysis::TableEnvelope> envelope() const override { return envelope_; }

 private:
  std::vector<analysis::TableEnvelope> envelope_;
};

// The force is −CD along the velocity.
class DragOnly final : public analysis::AeroModel {
 public:
  explicit DragOnly(double cd, std::vector<analysis::TableEnvelope> envelope = {})
      : cd_(cd), envelope_(std::move(envelope)) {}
  [[nodiscard]] analysis::BodyCoefficients coefficients(const analysis::FlowState& s) const override {
    const double a = s.alpha_deg * analysis::rad_per_deg, b = s.beta_deg * analysis::rad_per_deg;
    return {-cd_ * std::cos(a) * std::cos(b), -cd_ * std::sin(b), -cd_ * std::sin(a) * std::cos(b), 0, 0, 0};
  }
  [[nodiscard]] std::vector<analysis::TableEnvelope> envelope() const override { return envelope_; }

 private:
  double cd_;
  std::vector<analysis::TableEnvelope> envelope_;
};

}  // namespace rotary::test

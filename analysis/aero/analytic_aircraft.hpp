#pragma once
// A built-in analytic aircraft for the simulated rig: a light trainer whose
// coefficients are the sum of its components' (B body, W wing, H horizontal tail,
// V vertical tail), so that a build-up test B, BW, BWH, BWHV shows what each adds.
//
// What it is meant to show, and how (α in degrees, Ω̄ = Ωb/2V, rotation about the
// velocity vector gives body rates p̂ = Ω̄ cosα cosβ, r̂ = Ω̄ sinα cosβ):
// - W: lift curve slope 4.5/rad, stall blended in around 16°; roll damping below
//   stall that turns propelling in an autorotation band around α = 32° (±9°): the
//   wing's rolling and yawing moments then grow with Ω̄ in the spin's sense.
// - B: crossflow lift, a destabilizing Munk pitching moment, a weakly unstable
//   directional moment and mild forebody yaw damping.
// - H: pitch stiffness (tail arm 3 c̄, area 0.2 S, downwash 0.4α before stall),
//   elevator effectiveness 0.5 per unit δe.
// - V: directional stability and yaw damping (sidewash from r at the tail, arm
//   0.4 b), rudder effectiveness 0.5; when H is present its wake shields V and
//   above all the rudder at high α (shielding grows from α 25° to 45°, to 70 % for
//   the fin and 80 % for the rudder) — the classic reason rudders fail to recover.
// Lateral terms are odd in (β, Ω̄, δa, δr), so the aircraft is mirror-symmetric.
#include <string>
#include <vector>

#include "analysis/aero/aero_model.hpp"

namespace rotary::analysis {

class AnalyticAircraft final : public AeroModel {
 public:
  // `components`: any of "B", "W", "H", "V" (others are refused).
  explicit AnalyticAircraft(std::vector<std::string> components);
  [[nodiscard]] BodyCoefficients coefficients(const FlowState& s) const override;
  [[nodiscard]] const std::vector<std::string>& components() const { return components_; }

  static constexpr const char* name = "trainer";

 private:
  std::vector<std::string> components_;
  bool body_ = false;
  bool wing_ = false;
  bool htail_ = false;
  bool vtail_ = false;
};

}  // namespace rotary::analysis

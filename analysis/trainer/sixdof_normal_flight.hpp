#pragma once
// Normal flight of a trainer generated from tunnel data (issue 16): the aircraft's own
// 6-DOF (sixdof_dynamics.hpp) on its aerodynamics, stepped one frame at a time with
// the pilot's surfaces (classical RK4 at the frame time, Boost.Odeint's stepper).
#include "analysis/simulation/sixdof_dynamics.hpp"
#include "analysis/trainer/trainer_model.hpp"

namespace rotary::analysis {

class SixDofNormalFlight {
 public:
  explicit SixDofNormalFlight(SixDofParameters p);  // its control schedule is replaced every frame

  // A wings-level glide at the true airspeed (no thrust: the only steady flight);
  // false when none trims there. Sets the state's displayed variables and the
  // elevator the glide needs.
  bool start(TrainerState& s, double tas_m_s, double altitude_m, double psi_deg, double& de_deg);
  void step(TrainerState& s, const ControlSetting& surfaces, double dt_s);
  // From the displayed state after a recovery: attitude, airspeed along (α, β), no rates.
  void resume(TrainerState& s);

 private:
  void show(TrainerState& s) const;

  SixDofSystem system_;
};

}  // namespace rotary::analysis

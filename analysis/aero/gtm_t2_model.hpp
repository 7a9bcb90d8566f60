#pragma once
// NASA's GTM T2 aerodynamic database as a build-up model, composed as the
// data/gtm-t2 README says: static(α,β) + rotary(α,β,Ω̄) + elevator(α,β,stab,δe) +
// rudder(α,β,δr) (positive δr by mirror symmetry) + right aileron(α,β,δa).
#include <memory>
#include <string_view>

#include "analysis/aero/buildup_model.hpp"

namespace rotary::analysis {

struct GtmT2Tables {
  std::string_view static_csv;
  std::string_view rotary_csv;
  std::string_view elevator_csv;
  std::string_view rudder_csv;
  std::string_view right_aileron_csv;
};

// The forced-oscillation rate increments (README: osc_*_rate_increment.csv), each
// over α and one non-dimensional oscillatory rate: p̂ = p_osc b/2V → dCY dCl dCn,
// q̂ = q_osc c̄/2V → dCX dCZ dCm, r̂ = r_osc b/2V → dCY dCl dCn.
struct GtmT2OscillationTables {
  std::string_view roll_csv;
  std::string_view pitch_csv;
  std::string_view yaw_csv;
};

// What the rig and the steady-spin predictor see: no rate terms beyond Ω̄ (a rotary
// balance turns steadily, so its oscillatory rates are zero by construction).
std::shared_ptr<const BuildupModel> make_gtm_t2_model(const GtmT2Tables& tables);

// The forced-oscillation tables are polynomial fits and are not zero at zero rate:
// at high α the roll table gives dCY ≈ −0.01…−0.026 at p̂ = 0, the yaw table
// dCY ≈ −0.02 at r̂ = 0, the pitch table dCm ≈ −0.01…−0.038 at q̂ = 0 (α 35–50°).
// Seed 000 adds dynamic derivatives times the oscillatory rates only, so by default
// each table's zero-rate value is taken off at every α (then in a steady rotation the
// 6-DOF sees exactly the rotary-balance model the predictor sees).
enum class OscillationOffsets { removed, as_tabulated };

// What the 6-DOF flies (seed 000, Eqs. 14–16): the model above plus the forced-
// oscillation increments, read through FlowState's p_hat, q_hat, r_hat. The
// simulation gives those only the oscillatory rates, so the rotary data and the
// dynamic derivatives do not count the steady rotation twice. Beyond a table's
// grid (α above 50° for pitch, 60° for yaw; |q̂| above 0.0075, …) GridTable holds
// the edge value: the increment stops growing, it is never extrapolated.
std::shared_ptr<const BuildupModel> make_gtm_t2_simulation_model(
    const GtmT2Tables& tables, const GtmT2OscillationTables& oscillation,
    OscillationOffsets offsets = OscillationOffsets::removed);

}  // namespace rotary::analysis

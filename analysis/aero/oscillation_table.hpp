#pragma once
// Forced-oscillation rate increments, the dynamic derivatives of seed 000's
// Eqs. 14–16, in the CSV form of GTM's osc_*_rate_increment.csv:
//
//   alpha_deg,q_hat,dCX,dCZ,dCm
//   -30,-0.0075,0.000668052,0.380956,0.264492
//   ...
//
// - first column alpha_deg; second the non-dimensional oscillatory rate, one of
//   p_hat = p_osc b/2V, q_hat = q_osc c̄/2V, r_hat = r_osc b/2V;
// - then one or more increments named dCX, dCY, dCZ, dCl, dCm, dCn (body axes,
//   about the moment reference centre, like the rotary-balance tables);
// - every (α, rate) combination once, in any order ('#' lines and blank lines are
//   skipped); the rates must reach from ≤ 0 to ≥ 0 (an oscillation is about zero).
#include <string>
#include <string_view>
#include <vector>

#include "analysis/aero/buildup_model.hpp"

namespace rotary::analysis {

struct OscillationTable {
  BuildupTerm term;                       // axes (alpha_deg, the rate), outputs the increments
  FlowVariable rate;                      // p_hat, q_hat or r_hat
  std::string rate_name;                  // as in the header: "p_hat", …
  std::vector<std::string> output_names;  // as in the header: "dCY", …
};

// Throws GridError (with line and column where the fault is in one place) or
// CsvSyntaxError.
OscillationTable parse_oscillation_table(std::string_view csv, const std::string& name);

// A term over (α, rate) minus its value at rate 0 for the same α. Forced-oscillation
// fits are not zero at zero rate (GTM's pitch table gives dCm ≈ −0.01…−0.038 at
// q̂ = 0 for α 35–50°); seed 000 multiplies derivatives by the oscillatory rates
// only, so a steady rotation should see the rotary-balance model alone. Evaluating
// at the grid nodes is exact, so the result has the same grid.
BuildupTerm without_zero_rate_offset(BuildupTerm t);

}  // namespace rotary::analysis

#pragma once
// The GTM T2 as the 6-DOF flies it: NASA's database (rotary-balance model plus the
// forced-oscillation increments) from the tables embedded in the binary, built once.
#include "analysis/aero/aero_model.hpp"

namespace rotary::simulations {

analysis::AeroModelPtr gtm_t2_simulation_model();

}  // namespace rotary::simulations

#pragma once
// Degrees at the edges, radians inside the math (docs/DESIGN.md "Conventions"): the
// two factors between them, named once.
#include <numbers>

namespace rotary::analysis {

inline constexpr double rad_per_deg = std::numbers::pi / 180.0;
inline constexpr double deg_per_rad = 180.0 / std::numbers::pi;
inline constexpr double two_pi = 2.0 * std::numbers::pi;  // a revolution

}  // namespace rotary::analysis

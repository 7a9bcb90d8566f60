#pragma once
// Physical plausibility of inputs, shared by every boundary that accepts them (HTTP,
// CSV import, runs). Each check names the offending field so the caller can report it.
#include <optional>
#include <string>

#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

struct FieldProblem {
  std::string field;    // e.g. "span_m"
  std::string message;  // e.g. "must be positive"
};

// Limits of the tested envelope a row may claim: beyond these a value is a typo.
inline constexpr double max_abs_alpha_deg = 180.0;
inline constexpr double max_abs_beta_deg = 90.0;
inline constexpr double max_abs_omega_b_2v = 2.0;
inline constexpr double max_abs_control_deg = 90.0;
// The atmosphere model covers the troposphere and the isothermal layer above it.
inline constexpr double min_altitude_m = -1000.0;
inline constexpr double max_altitude_m = 20000.0;

std::optional<FieldProblem> check_reference(const ReferenceGeometry& ref);
std::optional<FieldProblem> check_mass_case(const MassCase& mc);
std::optional<FieldProblem> check_controls(const ControlSetting& c);
// Only the set-point (α, β, Ω̄) and controls; coefficients need only be finite.
std::optional<FieldProblem> check_test_point(const TestPoint& p);

}  // namespace rotary::analysis

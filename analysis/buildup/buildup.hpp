#pragma once
// Component build-up: which configuration adds which components to which, and the
// increment a component brings at one test condition (W = BW − B, H = BWH − BW, …).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

struct BuildupMember {
  std::int64_t id = 0;
  std::string name;
  std::vector<std::string> components;  // e.g. B, W, H
};

// Where a member stands in the build-up: the member it adds to (its base) and what
// it adds. The base is the member with the most components that are all among this
// member's and strictly fewer (the lowest id among equals, so the answer does not
// depend on listing order). A member with no components stated, or none below it,
// has no base.
struct BuildupLink {
  std::optional<std::size_t> base;  // index into the members
  std::string adds;  // the components beyond the base's, in this member's order ("W", "HV", "Strake+Fin")
};

std::vector<BuildupLink> buildup_links(std::span<const BuildupMember> members);

// Members in build-up order: fewer components first, then by id, so that a base
// always comes before what is built on it.
std::vector<std::size_t> buildup_order(std::span<const BuildupMember> members);

// Repeated measurements of one condition taken as one: the mean of each coefficient
// and its standard uncertainty. When every repeat carries an uncertainty they are
// taken as independent, u = √Σu² / n; otherwise, with two or more repeats, the
// standard error of their scatter, s / √n; otherwise none is known.
struct CombinedPoint {
  std::size_t repeats = 0;
  BodyCoefficients coefficients;
  LiftDrag lift_drag;
  std::optional<std::array<double, coefficient_count>> uncertainty;
};

// Throws std::invalid_argument for no points.
CombinedPoint combine_repeats(std::span<const TestPoint> points);

// What a component adds at one condition, with uncertainty when both sides have
// one (the two measurements are independent, so variances add).
struct ComponentIncrement {
  BodyCoefficients coefficients;
  LiftDrag lift_drag;
  std::optional<std::array<double, coefficient_count>> uncertainty;
};

ComponentIncrement increment_over(const CombinedPoint& with, const CombinedPoint& base);

}  // namespace rotary::analysis

#pragma once
// Interpolation between tested control settings (docs/DESIGN.md: "control settings
// between tested ones are interpolated"). A rotary-balance campaign tests a few
// settings — neutral, pro-spin, recovery, one control alone — not a lattice, so the
// settings are treated as scattered points in (δe, δa, δr) degrees:
// - they span a point, a line or a plane (found by SVD of the centred settings);
//   all three axes varying independently is refused — no campaign we know of tests
//   enough settings to fill a volume;
// - on a line, linear between neighbours; on a plane, linear on the triangles of
//   the settings' Delaunay triangulation (no slivers where it can be helped);
// - a setting off the line or plane is projected onto it (what no dataset varies
//   is held), and one outside the tested range is moved to the nearest tested edge,
//   as GridTable holds its axes: never extrapolated.
// Exact at a tested setting, continuous, and exact for coefficients linear in the
// controls (tested against such a manufactured case).
#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

class ControlSpaceError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ControlWeight {
  std::size_t index = 0;  // into the settings given to the constructor
  double weight = 0.0;
};

// At most three settings take part in one interpolation; the weights sum to 1.
struct ControlWeights {
  std::array<ControlWeight, 3> terms{};
  std::size_t count = 0;
};

// A setting in the coordinates of the line or plane the settings span.
struct SpanPoint {
  double x = 0.0;
  double y = 0.0;
};

class ControlInterpolation {
 public:
  // Throws ControlSpaceError on no settings, two the same (to 0.001°), more than
  // 64, or settings spanning all three axes.
  explicit ControlInterpolation(const std::vector<ControlSetting>& settings);

  [[nodiscard]] ControlWeights weights(const ControlSetting& c) const;
  // How far (degrees, Euclidean in δe, δa, δr) a setting is from the tested ones:
  // from the nearest point of their line segment or triangulated hull, counting
  // what is off the line or plane too. Zero at and between tested settings.
  [[nodiscard]] double distance_outside_deg(const ControlSetting& c) const;
  [[nodiscard]] std::size_t dimension() const { return dimension_; }  // 0, 1 or 2
  [[nodiscard]] const std::vector<std::array<std::size_t, 3>>& triangles() const { return triangles_; }

 private:
  using Point2 = SpanPoint;
  void triangulate();
  [[nodiscard]] Point2 project(const ControlSetting& c) const;
  [[nodiscard]] ControlWeights on_line(double t) const;
  [[nodiscard]] ControlWeights on_plane(Point2 p) const;

  std::vector<ControlSetting> settings_;
  std::size_t dimension_ = 0;
  std::array<double, 3> origin_{};
  std::array<std::array<double, 3>, 2> basis_{};  // orthonormal directions of the span
  std::vector<Point2> coords_;                    // each setting in the span's coordinates
  std::vector<std::size_t> by_coordinate_;        // on a line: settings ordered along it
  std::vector<std::array<std::size_t, 3>> triangles_;
  std::vector<std::array<std::size_t, 2>> hull_edges_;  // edges of one triangle only
};

}  // namespace rotary::analysis

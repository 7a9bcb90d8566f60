#include "analysis/aero/control_interpolation.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

namespace rotary::analysis {
namespace {

constexpr std::size_t max_settings = 64;  // the triangulation below is O(n⁴)
constexpr double same_setting_deg = 1e-3;

std::array<double, 3> as_array(const ControlSetting& c) { return {c.de_deg, c.da_deg, c.dr_deg}; }

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace

ControlInterpolation::ControlInterpolation(const std::vector<ControlSetting>& settings) : settings_(settings) {
  const std::size_t n = settings.size();
  if (n == 0) throw ControlSpaceError("no control settings to interpolate between");
  if (n > max_settings) {
    throw ControlSpaceError(std::to_string(n) + " control settings: at most " + std::to_string(max_settings));
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const auto a = as_array(settings[i]);
      const auto b = as_array(settings[j]);
      if (std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) < same_setting_deg) {
        throw ControlSpaceError("control settings " + std::to_string(i) + " and " + std::to_string(j) +
                                " are the same");
      }
    }
  }
  for (const auto& s : settings) {
    const auto a = as_array(s);
    for (std::size_t k = 0; k < 3; ++k) origin_[k] += a[k] / static_cast<double>(n);
  }
  coords_.resize(n);
  if (n == 1) return;

  Eigen::MatrixXd centred(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = as_array(settings[i]);
    for (std::size_t k = 0; k < 3; ++k) {
      centred(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = a[k] - origin_[k];
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  const Eigen::VectorXd sigma = svd.singularValues();
  // Settings are given to hundredths of a degree: a spread a million times smaller
  // than the largest is rounding, not a direction that was tested.
  const double tolerance = 1e-6 * std::max(1.0, sigma(0));
  std::size_t rank = 0;
  for (Eigen::Index k = 0; k < sigma.size(); ++k) rank += sigma(k) > tolerance ? 1U : 0U;
  if (rank >= 3) {
    throw ControlSpaceError(
        "the control settings vary δe, δa and δr independently; interpolation is over a line or a plane of "
        "settings (keep one control, or one combination, fixed)");
  }
  dimension_ = rank;
  for (std::size_t d = 0; d < rank; ++d) {
    for (Eigen::Index k = 0; k < 3; ++k)
      basis_[d][static_cast<std::size_t>(k)] = svd.matrixV()(k, static_cast<Eigen::Index>(d));
  }
  for (std::size_t i = 0; i < n; ++i) coords_[i] = project(settings[i]);

  if (dimension_ == 1) {
    by_coordinate_.resize(n);
    for (std::size_t i = 0; i < n; ++i) by_coordinate_[i] = i;
    std::sort(by_coordinate_.begin(), by_coordinate_.end(),
              [&](std::size_t a, std::size_t b) { return coords_[a].x < coords_[b].x; });
    return;
  }
  triangulate();
}

namespace {

using Triangle = std::array<std::size_t, 3>;

// Delaunay by definition: every non-degenerate triangle (counter-clockwise) whose
// circumcircle holds no other setting. Cocircular settings (a square of a lattice)
// give overlapping candidates.
std::vector<Triangle> empty_circle_triangles(const std::vector<SpanPoint>& P, double area_eps, double circle_eps) {
  const std::size_t n = P.size();
  std::vector<Triangle> out;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        const double orient = cross(P[j].x - P[i].x, P[j].y - P[i].y, P[k].x - P[i].x, P[k].y - P[i].y);
        if (std::abs(orient) <= area_eps) continue;
        const Triangle t = orient > 0 ? Triangle{i, j, k} : Triangle{i, k, j};
        bool empty = true;
        for (std::size_t m = 0; m < n && empty; ++m) {
          if (m == i || m == j || m == k) continue;
          const auto& d = P[m];
          const double ax = P[t[0]].x - d.x, ay = P[t[0]].y - d.y;
          const double bx = P[t[1]].x - d.x, by = P[t[1]].y - d.y;
          const double cx = P[t[2]].x - d.x, cy = P[t[2]].y - d.y;
          const double det = (ax * ax + ay * ay) * cross(bx, by, cx, cy) - (bx * bx + by * by) * cross(ax, ay, cx, cy) +
                             (cx * cx + cy * cy) * cross(ax, ay, bx, by);
          empty = det <= circle_eps;
        }
        if (empty) out.push_back(t);
      }
    }
  }
  return out;
}

// Two counter-clockwise triangles share no interior when one's edge has the other
// wholly on its right (convex sets: a separating edge exists if any does).
bool separated_by_edges_of(const std::vector<SpanPoint>& P, const Triangle& a, const Triangle& b, double area_eps) {
  for (std::size_t e = 0; e < 3; ++e) {
    const SpanPoint p0 = P[a[e]];
    const SpanPoint p1 = P[a[(e + 1) % 3]];
    bool all_right = true;
    for (const std::size_t v : b) {
      all_right = all_right && cross(p1.x - p0.x, p1.y - p0.y, P[v].x - p0.x, P[v].y - p0.y) <= area_eps;
    }
    if (all_right) return true;
  }
  return false;
}

double triangle_area(const std::vector<SpanPoint>& P, const Triangle& t) {
  return 0.5 * cross(P[t[1]].x - P[t[0]].x, P[t[1]].y - P[t[0]].y, P[t[2]].x - P[t[0]].x, P[t[2]].y - P[t[0]].y);
}

// Edges of one triangle only: the hull of the triangulation.
std::vector<std::array<std::size_t, 2>> outer_edges(const std::vector<Triangle>& triangles) {
  std::map<std::array<std::size_t, 2>, int> edge_use;
  for (const auto& t : triangles) {
    for (std::size_t e = 0; e < 3; ++e) {
      edge_use[{std::min(t[e], t[(e + 1) % 3]), std::max(t[e], t[(e + 1) % 3])}] += 1;
    }
  }
  std::vector<std::array<std::size_t, 2>> out;
  for (const auto& [edge, uses] : edge_use) {
    if (uses == 1) out.push_back(edge);
  }
  return out;
}

// The area of the points' convex hull (Andrew's monotone chain).
double convex_hull_area(std::vector<SpanPoint> pts) {
  const std::size_t n = pts.size();
  std::sort(pts.begin(), pts.end(),
            [](const SpanPoint& a, const SpanPoint& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<SpanPoint> hull(2 * n);
  std::size_t h = 0;
  const auto turns_left = [&](const SpanPoint& p) {
    return cross(hull[h - 1].x - hull[h - 2].x, hull[h - 1].y - hull[h - 2].y, p.x - hull[h - 2].x,
                 p.y - hull[h - 2].y) > 0;
  };
  for (std::size_t i = 0; i < n; ++i) {  // lower hull
    while (h >= 2 && !turns_left(pts[i])) --h;
    hull[h++] = pts[i];
  }
  for (std::size_t i = n - 1, lower = h + 1; i-- > 0;) {  // upper hull
    while (h >= lower && !turns_left(pts[i])) --h;
    hull[h++] = pts[i];
  }
  --h;  // the first point, reached again
  double area = 0.0;
  for (std::size_t i = 0; i < h; ++i)
    area += 0.5 * cross(hull[i].x, hull[i].y, hull[(i + 1) % h].x, hull[(i + 1) % h].y);
  return area;
}

}  // namespace

// Of the empty-circle candidates, the first that fit, in index order, make the
// triangulation; it must tile the settings' convex hull.
void ControlInterpolation::triangulate() {
  double span = 0.0;
  for (const auto& p : coords_) span = std::max({span, std::abs(p.x), std::abs(p.y)});
  const double area_eps = 1e-9 * span * span;
  const double circle_eps = 1e-9 * span * span * span * span;
  double area = 0.0;
  for (const auto& t : empty_circle_triangles(coords_, area_eps, circle_eps)) {
    const bool fits = std::all_of(triangles_.begin(), triangles_.end(), [&](const auto& u) {
      return separated_by_edges_of(coords_, t, u, area_eps) || separated_by_edges_of(coords_, u, t, area_eps);
    });
    if (!fits) continue;
    triangles_.push_back(t);
    area += triangle_area(coords_, t);
  }
  hull_edges_ = outer_edges(triangles_);
  const double hull_area = convex_hull_area(coords_);
  if (std::abs(area - hull_area) > 1e-9 * std::max(1.0, hull_area)) {
    throw std::logic_error("control-setting triangulation covers " + std::to_string(area) + " of a hull of " +
                           std::to_string(hull_area));
  }
}

ControlInterpolation::Point2 ControlInterpolation::project(const ControlSetting& c) const {
  const auto a = as_array(c);
  std::array<double, 2> out{};
  for (std::size_t d = 0; d < 2; ++d) {
    for (std::size_t k = 0; k < 3; ++k) out[d] += basis_[d][k] * (a[k] - origin_[k]);
  }
  return {out[0], out[1]};
}

ControlWeights ControlInterpolation::weights(const ControlSetting& c) const {
  if (dimension_ == 0) return {{{{0, 1.0}}}, 1};
  const Point2 p = project(c);
  return dimension_ == 1 ? on_line(p.x) : on_plane(p);
}

double ControlInterpolation::distance_outside_deg(const ControlSetting& c) const {
  // The weights interpolate at the held setting (the projection, moved onto the
  // hull where it falls outside): its distance from c is what was not tested.
  const ControlWeights w = weights(c);
  std::array<double, 3> held{};
  for (std::size_t i = 0; i < w.count; ++i) {
    const auto s = as_array(settings_[w.terms[i].index]);
    for (std::size_t k = 0; k < 3; ++k) held[k] += w.terms[i].weight * s[k];
  }
  const auto a = as_array(c);
  return std::hypot(a[0] - held[0], a[1] - held[1], a[2] - held[2]);
}

ControlWeights ControlInterpolation::on_line(double t) const {
  const auto& order = by_coordinate_;
  if (t <= coords_[order.front()].x) return {{{{order.front(), 1.0}}}, 1};
  if (t >= coords_[order.back()].x) return {{{{order.back(), 1.0}}}, 1};
  std::size_t hi = 1;
  while (coords_[order[hi]].x < t) ++hi;
  const double t0 = coords_[order[hi - 1]].x;
  const double t1 = coords_[order[hi]].x;
  const double w = (t - t0) / (t1 - t0);
  return {{{{order[hi - 1], 1.0 - w}, {order[hi], w}}}, 2};
}

ControlWeights ControlInterpolation::on_plane(Point2 p) const {
  const auto& P = coords_;
  for (const auto& t : triangles_) {
    const Point2 a = P[t[0]], b = P[t[1]], c = P[t[2]];
    const double area = cross(b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y);
    const double wa = cross(b.x - p.x, b.y - p.y, c.x - p.x, c.y - p.y) / area;
    const double wb = cross(c.x - p.x, c.y - p.y, a.x - p.x, a.y - p.y) / area;
    const double wc = 1.0 - wa - wb;
    constexpr double inside = -1e-12;
    if (wa >= inside && wb >= inside && wc >= inside) {
      const double sa = std::max(0.0, wa), sb = std::max(0.0, wb), sc = std::max(0.0, wc);
      const double sum = sa + sb + sc;
      return {{{{t[0], sa / sum}, {t[1], sb / sum}, {t[2], sc / sum}}}, 3};
    }
  }
  // Outside the tested settings: the nearest point of the hull's edges.
  double best = std::numeric_limits<double>::infinity();
  ControlWeights out;
  for (const auto& [i, j] : hull_edges_) {
    const Point2 a = P[i], b = P[j];
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double w = std::clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    const double d = std::hypot(a.x + w * ex - p.x, a.y + w * ey - p.y);
    if (d < best) {
      best = d;
      out = {{{{i, 1.0 - w}, {j, w}}}, 2};
    }
  }
  return out;
}

}  // namespace rotary::analysis

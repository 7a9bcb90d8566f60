#include "analysis/prediction/spin_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>

#include "analysis/aircraft/units.hpp"

namespace rotary::analysis::spin {
namespace {

// Repeated points are averaged; keys are rounded so that 10 and 10.0000000001 are one.
double key(double v) { return std::round(v * 1e6) / 1e6; }

// What is sorted: the condition and where the point is in the input, 32 bytes instead
// of the whole point.
struct Key {
  double a, b, w;
  std::uint32_t index;
};

bool same_condition(const Key& x, const Key& y) { return x.a == y.a && x.b == y.b && x.w == y.w; }

std::vector<Key> sorted_keys(const std::vector<TestPoint>& points) {
  std::vector<Key> keys;
  keys.reserve(points.size());
  // α and β repeat from point to point in a grid: their keys are rounded once per change.
  double alpha = std::numeric_limits<double>::quiet_NaN();
  double beta = alpha;
  double alpha_key = 0.0;
  double beta_key = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!(p.alpha_deg == alpha)) alpha_key = key(alpha = p.alpha_deg);
    if (!(p.beta_deg == beta)) beta_key = key(beta = p.beta_deg);
    keys.push_back({alpha_key, beta_key, key(p.omega_b_2v), static_cast<std::uint32_t>(i)});
  }
  const auto before = [](const Key& x, const Key& y) {
    if (x.a != y.a) return x.a < y.a;
    if (x.b != y.b) return x.b < y.b;
    return x.w < y.w;
  };
  // Sorted, equal conditions are neighbours, kept in input order by the stable sort.
  // Tables and runs usually arrive in grid order already: then the check is all the
  // sorting.
  if (!std::is_sorted(keys.begin(), keys.end(), before)) std::stable_sort(keys.begin(), keys.end(), before);
  return keys;
}

// Moments moved from the MRC to the cg.
struct CgTransfer {
  double delta;     // Δ > 0: cg aft of the MRC, in c̄
  double delta_cb;  // Δ c̄/b, for Cn from CY

  [[nodiscard]] Sample sample(const TestPoint& p, double omega) const {
    const auto& c = p.coefficients;
    return {omega, c.cm - delta * c.cz, c.cl, c.cn + delta_cb * c.cy, p.lift_drag.c_lift, p.lift_drag.c_drag};
  }
};

// The mean of the points keys[i, j), which share one condition.
Sample combined(const SpinPredictionInputs& in, const CgTransfer& cg, const std::vector<Key>& keys, std::size_t i,
                std::size_t j) {
  Sample sum = cg.sample(in.points[keys[i].index], keys[i].w);
  if (j == i + 1) return sum;  // the usual case, without the divisions
  for (std::size_t k = i + 1; k < j; ++k) {
    const Sample t = cg.sample(in.points[keys[k].index], keys[k].w);
    sum.cm += t.cm;
    sum.cl += t.cl;
    sum.cn += t.cn;
    sum.c_lift += t.c_lift;
    sum.c_drag += t.c_drag;
  }
  const double n = static_cast<double>(j - i);
  sum.cm /= n;
  sum.cl /= n;
  sum.cn /= n;
  sum.c_lift /= n;
  sum.c_drag /= n;
  return sum;
}

// The tested β in order, each once, with their cosines and sines; the trigonometry
// of each α; the β nearest 0 per α.
void add_directionless(Grid& g) {
  for (const auto& c : g.columns) {
    const auto at = std::lower_bound(g.betas.begin(), g.betas.end(), c.beta_deg);
    if (at == g.betas.end() || *at != c.beta_deg) g.betas.insert(at, c.beta_deg);
  }
  std::vector<std::pair<double, double>> trig;  // cos β, sin β, as g.betas
  trig.reserve(g.betas.size());
  for (const double b : g.betas) trig.emplace_back(std::cos(b * rad_per_deg), std::sin(b * rad_per_deg));
  for (auto& c : g.columns) {
    c.beta_index =
        static_cast<std::size_t>(std::lower_bound(g.betas.begin(), g.betas.end(), c.beta_deg) - g.betas.begin());
    std::tie(c.cos_b, c.sin_b) = trig[c.beta_index];
  }
  for (auto& r : g.rows) {
    const double a = r.alpha_deg * rad_per_deg;
    r.sin_a = std::sin(a);
    r.cos_a = std::cos(a);
    r.sin_2a = std::sin(2.0 * a);
    const auto cols = g.columns_of(r);
    const auto nearest = std::min_element(cols.begin(), cols.end(), [](const Column& x, const Column& y) {
      return std::abs(x.beta_deg) < std::abs(y.beta_deg);
    });
    r.nearest = r.first + static_cast<std::size_t>(nearest - cols.begin());
  }
}

}  // namespace

Sample lerp(const Sample& a, const Sample& b, double t) {
  const auto mix = [t](double x, double y) { return x + t * (y - x); };
  return {mix(a.omega, b.omega), mix(a.cm, b.cm),         mix(a.cl, b.cl),
          mix(a.cn, b.cn),       mix(a.c_lift, b.c_lift), mix(a.c_drag, b.c_drag)};
}

Grid build_grid(const SpinPredictionInputs& in) {
  const auto& ref = in.reference;
  // Positions are fractions of c̄ aft of the leading edge: Δ > 0 is a cg aft of the MRC.
  const double delta = in.mass_case.cg_x_frac_chord - ref.mrc_x_frac_chord;
  const CgTransfer cg{delta, delta * (ref.chord_m / ref.span_m)};
  const std::vector<Key> keys = sorted_keys(in.points);
  Grid g;
  g.samples.reserve(keys.size());
  // One pass: a new condition is a sample, a new (α, β) a column, a new α a row.
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i + 1;
    while (j < keys.size() && same_condition(keys[j], keys[i])) ++j;
    const bool new_row = i == 0 || keys[i].a != keys[i - 1].a;
    if (new_row) {
      if (!g.rows.empty()) g.rows.back().last = g.columns.size();
      g.rows.push_back({.alpha_deg = keys[i].a, .first = g.columns.size()});
    }
    if (new_row || keys[i].b != keys[i - 1].b) {
      if (!g.columns.empty()) g.columns.back().last = g.samples.size();
      g.columns.push_back({.beta_deg = keys[i].b, .first = g.samples.size()});
    }
    g.samples.push_back(combined(in, cg, keys, i, j));
    i = j;
  }
  if (!g.rows.empty()) g.rows.back().last = g.columns.size();
  if (!g.columns.empty()) g.columns.back().last = g.samples.size();
  g.distinct = g.samples.size();
  add_directionless(g);
  return g;
}

}  // namespace rotary::analysis::spin

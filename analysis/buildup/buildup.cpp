#include "analysis/buildup/buildup.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace rotary::analysis {
namespace {

bool contains(const std::vector<std::string>& set, const std::string& c) {
  return std::find(set.begin(), set.end(), c) != set.end();
}

// Every component of `small` is in `big`, and `big` has more: duplicates in a list
// count once, since "B,W,W" is still body and wing.
bool strict_subset(const std::vector<std::string>& small, const std::vector<std::string>& big) {
  std::vector<std::string> s = small;
  std::vector<std::string> b = big;
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return s.size() < b.size() && std::includes(b.begin(), b.end(), s.begin(), s.end());
}

std::size_t distinct_count(const std::vector<std::string>& v) {
  std::vector<std::string> s = v;
  std::sort(s.begin(), s.end());
  return static_cast<std::size_t>(std::unique(s.begin(), s.end()) - s.begin());
}

}  // namespace

std::vector<BuildupLink> buildup_links(std::span<const BuildupMember> members) {
  std::vector<BuildupLink> links(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    const auto& m = members[i];
    if (m.components.empty()) continue;
    std::optional<std::size_t> best;
    for (std::size_t j = 0; j < members.size(); ++j) {
      const auto& cand = members[j];
      if (j == i || cand.components.empty() || !strict_subset(cand.components, m.components)) continue;
      if (!best) {
        best = j;
        continue;
      }
      const auto n_cand = distinct_count(cand.components);
      const auto n_best = distinct_count(members[*best].components);
      if (n_cand > n_best || (n_cand == n_best && cand.id < members[*best].id)) best = j;
    }
    links[i].base = best;
    if (!best) continue;
    std::vector<std::string> added;
    for (const auto& c : m.components) {
      if (!contains(members[*best].components, c) && !contains(added, c)) added.push_back(c);
    }
    // One-letter codes read as the paper writes them (HV); longer ones need a separator.
    const bool letters = std::all_of(added.begin(), added.end(), [](const std::string& c) { return c.size() == 1; });
    for (std::size_t k = 0; k < added.size(); ++k) {
      if (k > 0 && !letters) links[i].adds += '+';
      links[i].adds += added[k];
    }
  }
  return links;
}

std::vector<std::size_t> buildup_order(std::span<const BuildupMember> members) {
  std::vector<std::size_t> order(members.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto na = distinct_count(members[a].components);
    const auto nb = distinct_count(members[b].components);
    if (na != nb) return na < nb;
    return members[a].id < members[b].id;
  });
  return order;
}

CombinedPoint combine_repeats(std::span<const TestPoint> points) {
  if (points.empty()) throw std::invalid_argument("combine_repeats: no points");
  const double n = static_cast<double>(points.size());
  std::array<double, coefficient_count> mean{};
  double c_lift = 0.0;
  double c_drag = 0.0;
  bool all_have_u = true;
  for (const auto& p : points) {
    const auto v = p.coefficients.as_array();
    for (std::size_t k = 0; k < coefficient_count; ++k) mean[k] += v[k];
    c_lift += p.lift_drag.c_lift;
    c_drag += p.lift_drag.c_drag;
    all_have_u = all_have_u && p.uncertainty.has_value();
  }
  for (auto& m : mean) m /= n;
  CombinedPoint out;
  out.repeats = points.size();
  out.coefficients = BodyCoefficients::from_array(mean);
  out.lift_drag = {c_lift / n, c_drag / n};
  std::array<double, coefficient_count> u{};
  if (all_have_u) {
    for (const auto& p : points) {
      for (std::size_t k = 0; k < coefficient_count; ++k) u[k] += (*p.uncertainty)[k] * (*p.uncertainty)[k];
    }
    for (auto& x : u) x = std::sqrt(x) / n;
    out.uncertainty = u;
  } else if (points.size() >= 2) {
    for (const auto& p : points) {
      const auto v = p.coefficients.as_array();
      for (std::size_t k = 0; k < coefficient_count; ++k) u[k] += (v[k] - mean[k]) * (v[k] - mean[k]);
    }
    for (auto& x : u) x = std::sqrt(x / (n - 1.0)) / std::sqrt(n);
    out.uncertainty = u;
  }
  return out;
}

ComponentIncrement increment_over(const CombinedPoint& with, const CombinedPoint& base) {
  const auto a = with.coefficients.as_array();
  const auto b = base.coefficients.as_array();
  std::array<double, coefficient_count> d{};
  for (std::size_t k = 0; k < coefficient_count; ++k) d[k] = a[k] - b[k];
  ComponentIncrement out;
  out.coefficients = BodyCoefficients::from_array(d);
  out.lift_drag = {with.lift_drag.c_lift - base.lift_drag.c_lift, with.lift_drag.c_drag - base.lift_drag.c_drag};
  if (with.uncertainty && base.uncertainty) {
    std::array<double, coefficient_count> u{};
    for (std::size_t k = 0; k < coefficient_count; ++k)
      u[k] = std::hypot((*with.uncertainty)[k], (*base.uncertainty)[k]);
    out.uncertainty = u;
  }
  return out;
}

}  // namespace rotary::analysis

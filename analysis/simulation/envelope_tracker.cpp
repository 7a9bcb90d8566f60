#include "analysis/simulation/envelope_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace rotary::analysis {

EnvelopeTracker::EnvelopeTracker(std::vector<TableEnvelope> tables) : check_(std::move(tables)) {
  for (const auto& t : check_.tables()) {
    first_track_.push_back(tracks_.size());
    tracks_.resize(tracks_.size() + t.axes.size() + 1);  // + 1: the control hull's
  }
}

EnvelopeTracker::Track& EnvelopeTracker::track(std::size_t table, std::size_t axis) {
  return tracks_[first_track_[table] + axis];
}

std::uint32_t EnvelopeTracker::observe(const FlowState& s, double t_s) {
  // What the previous state was outside of lasted until now.
  if (last_t_s_) {
    const double dt = t_s - *last_t_s_;
    if (!excess_.empty()) total_outside_s_ += dt;
    for (const auto& e : excess_) track(e.table, e.axis).outside_s += dt;
  }
  last_t_s_ = t_s;
  const std::uint32_t mask = check_.outside(s, excess_);
  if (mask != 0 && !first_exit_s_) first_exit_s_ = t_s;
  for (const auto& e : excess_) {
    Track& tr = track(e.table, e.axis);
    if (!tr.first_exit_s) tr.first_exit_s = t_s;
    const auto& axes = check_.tables()[e.table].axes;
    const double beyond = e.axis < axes.size() ? std::max(axes[e.axis].lo - e.value, e.value - axes[e.axis].hi)
                                               : e.value;  // degrees from the hull
    if (!(beyond <= tr.worst_excess)) {                    // NaN is the worst there is
      tr.worst_excess = beyond;
      tr.worst = e.value;
    }
  }
  return mask;
}

EnvelopeExcursion EnvelopeTracker::excursion(std::size_t table, std::size_t axis, const Track& tr) const {
  const auto& t = check_.tables()[table];
  EnvelopeExcursion x;
  x.table = t.table;
  if (axis < t.axes.size()) {
    x.variable = std::string(flow_variable_name(t.axes[axis].variable));
    x.lo = t.axes[axis].lo;
    x.hi = t.axes[axis].hi;
  } else {
    x.variable = std::string(control_hull_variable);
  }
  x.first_exit_s = tr.first_exit_s.value_or(0.0);
  x.outside_s = tr.outside_s;
  x.worst = tr.worst;
  return x;
}

std::optional<EnvelopeExcursion> EnvelopeTracker::last_exit() const {
  if (excess_.empty()) return std::nullopt;
  const auto& e = excess_.front();
  EnvelopeExcursion x = excursion(e.table, e.axis, tracks_[first_track_[e.table] + e.axis]);
  x.worst = e.value;  // where it is now, not the worst so far
  return x;
}

EnvelopeSummary EnvelopeTracker::summary() const {
  EnvelopeSummary out;
  for (const auto& t : check_.tables()) out.tables.push_back(t.table);
  out.outside_s = total_outside_s_;
  out.first_exit_s = first_exit_s_;
  for (std::size_t t = 0; t < check_.tables().size(); ++t) {
    const std::size_t axes = check_.tables()[t].axes.size() + 1;
    for (std::size_t a = 0; a < axes; ++a) {
      const Track& tr = tracks_[first_track_[t] + a];
      if (tr.first_exit_s) out.excursions.push_back(excursion(t, a, tr));
    }
  }
  std::stable_sort(out.excursions.begin(), out.excursions.end(),
                   [](const auto& a, const auto& b) { return a.first_exit_s < b.first_exit_s; });
  return out;
}

}  // namespace rotary::analysis

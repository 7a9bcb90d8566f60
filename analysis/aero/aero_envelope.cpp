#include "analysis/aero/aero_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/text/enum_names.hpp"

namespace rotary::analysis {
namespace {

constexpr EnumNames<FlowVariable, 10> flow_variable_names{{{
    {FlowVariable::alpha_deg, "alpha_deg"},
    {FlowVariable::beta_deg, "beta_deg"},
    {FlowVariable::omega_b_2v, "omega_b_2v"},
    {FlowVariable::de_deg, "de_deg"},
    {FlowVariable::da_deg, "da_deg"},
    {FlowVariable::dr_deg, "dr_deg"},
    {FlowVariable::stab_deg, "stab_deg"},
    {FlowVariable::p_hat, "p_hat"},
    {FlowVariable::q_hat, "q_hat"},
    {FlowVariable::r_hat, "r_hat"},
}}};

// A state on a table's edge is inside it: trims and tests sit on tested values,
// and the arithmetic that derived α from the velocity must not push them out.
double edge_tolerance(double lo, double hi) { return 1e-9 * std::max({1.0, std::abs(lo), std::abs(hi)}); }

// Settings are given to hundredths of a degree (ControlInterpolation's rounding).
constexpr double hull_tolerance_deg = 1e-6;

}  // namespace

double flow_value(const FlowState& s, FlowVariable v) {
  switch (v) {
    case FlowVariable::alpha_deg:
      return s.alpha_deg;
    case FlowVariable::beta_deg:
      return s.beta_deg;
    case FlowVariable::omega_b_2v:
      return s.omega_b_2v;
    case FlowVariable::de_deg:
      return s.controls.de_deg;
    case FlowVariable::da_deg:
      return s.controls.da_deg;
    case FlowVariable::dr_deg:
      return s.controls.dr_deg;
    case FlowVariable::stab_deg:
      return s.stab_deg;
    case FlowVariable::p_hat:
      return s.p_hat;
    case FlowVariable::q_hat:
      return s.q_hat;
    case FlowVariable::r_hat:
      return s.r_hat;
  }
  return 0.0;
}

std::string_view flow_variable_name(FlowVariable v) { return flow_variable_names.name(v); }

std::optional<FlowVariable> flow_variable_from_name(std::string_view text) { return flow_variable_names.value(text); }

EnvelopeCheck::EnvelopeCheck(std::vector<TableEnvelope> tables) : tables_(std::move(tables)) {
  if (tables_.size() > max_envelope_tables) {
    throw std::invalid_argument(std::to_string(tables_.size()) + " aerodynamic tables: at most " +
                                std::to_string(max_envelope_tables) + " can be tracked");
  }
  for (std::size_t t = 0; t < tables_.size(); ++t) {
    const auto& axes = tables_[t].axes;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      if (!(axes[a].lo <= axes[a].hi)) {
        throw std::invalid_argument("table " + tables_[t].table + ": the range of " +
                                    std::string(flow_variable_name(axes[a].variable)) + " is empty");
      }
      const double tol = edge_tolerance(axes[a].lo, axes[a].hi);
      bounds_.push_back({t, a, axes[a].variable, axes[a].lo - tol, axes[a].hi + tol});
    }
  }
}

std::uint32_t EnvelopeCheck::outside(const FlowState& s, std::vector<AxisExcess>& excess) const {
  excess.clear();
  std::uint32_t mask = 0;
  for (const auto& b : bounds_) {
    const double v = flow_value(s, b.variable);
    // NaN is outside every range: a model cannot have data there.
    if (v >= b.lo && v <= b.hi) continue;
    mask |= 1U << b.table;
    excess.push_back({b.table, b.axis, v});
  }
  const ControlSetting& c = s.controls;
  const bool same = hull_cached_ && c.de_deg == hull_controls_.de_deg && c.da_deg == hull_controls_.da_deg &&
                    c.dr_deg == hull_controls_.dr_deg;
  if (!same) {
    hull_distance_deg_.assign(tables_.size(), 0.0);
    for (std::size_t t = 0; t < tables_.size(); ++t) {
      if (tables_[t].control_hull) hull_distance_deg_[t] = tables_[t].control_hull->distance_outside_deg(c);
    }
    hull_controls_ = c;
    hull_cached_ = true;
  }
  for (std::size_t t = 0; t < tables_.size(); ++t) {
    if (!tables_[t].control_hull) continue;
    const double d = hull_distance_deg_[t];
    if (!(d <= hull_tolerance_deg)) {
      mask |= 1U << t;
      excess.push_back({t, tables_[t].axes.size(), d});
    }
  }
  return mask;
}

}  // namespace rotary::analysis

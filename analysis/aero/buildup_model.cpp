#include "analysis/aero/buildup_model.hpp"

#include <array>

namespace rotary::analysis {
namespace {

FlowVariable variable_named(const std::string& name, const std::string& term) {
  static const std::array<std::pair<const char*, FlowVariable>, 11> names = {{{"alpha_deg", FlowVariable::alpha_deg},
                                                                              {"beta_deg", FlowVariable::beta_deg},
                                                                              {"omega_b_2v", FlowVariable::omega_b_2v},
                                                                              {"de_deg", FlowVariable::de_deg},
                                                                              {"da_deg", FlowVariable::da_deg},
                                                                              {"da_right_deg", FlowVariable::da_deg},
                                                                              {"dr_deg", FlowVariable::dr_deg},
                                                                              {"stab_deg", FlowVariable::stab_deg},
                                                                              {"p_hat", FlowVariable::p_hat},
                                                                              {"q_hat", FlowVariable::q_hat},
                                                                              {"r_hat", FlowVariable::r_hat}}};
  for (const auto& [n, v] : names) {
    if (name == n) return v;
  }
  throw GridError(term + ": '" + name + "' is not a flow variable");
}

Coefficient coefficient_named(std::string name, const std::string& term) {
  if (name.size() > 1 && name.front() == 'd') name.erase(0, 1);
  static const std::array<std::pair<const char*, Coefficient>, 6> names = {{{"CX", Coefficient::cx},
                                                                            {"CY", Coefficient::cy},
                                                                            {"CZ", Coefficient::cz},
                                                                            {"Cl", Coefficient::cl},
                                                                            {"Cm", Coefficient::cm},
                                                                            {"Cn", Coefficient::cn}}};
  for (const auto& [n, c] : names) {
    if (name == n) return c;
  }
  throw GridError(term + ": '" + name + "' is not a coefficient");
}

bool is_lateral(Coefficient c) { return c == Coefficient::cy || c == Coefficient::cl || c == Coefficient::cn; }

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

BuildupModel::BuildupModel(std::vector<BuildupTerm> terms) : terms_(std::move(terms)) {
  for (const auto& t : terms_) {
    if (t.axes.size() != t.table.dimensions() || t.outputs.size() != t.table.outputs()) {
      throw GridError("term " + t.name + ": axes or outputs do not match its table");
    }
  }
}

BodyCoefficients BuildupModel::coefficients(const FlowState& s) const {
  std::array<double, coefficient_count> sum{};
  std::array<double, 8> x{};
  std::array<double, coefficient_count> out{};
  for (const auto& t : terms_) {
    const bool mirrored = t.mirror_when_positive && flow_value(s, *t.mirror_when_positive) > 0.0;
    for (std::size_t d = 0; d < t.axes.size(); ++d) {
      double v = flow_value(s, t.axes[d]);
      if (mirrored && (t.axes[d] == *t.mirror_when_positive || t.axes[d] == FlowVariable::beta_deg)) v = -v;
      x[d] = v;
    }
    t.table.evaluate(std::span<const double>(x.data(), t.axes.size()), std::span<double>(out.data(), t.outputs.size()));
    for (std::size_t k = 0; k < t.outputs.size(); ++k) {
      const double sign = mirrored && is_lateral(t.outputs[k]) ? -1.0 : 1.0;
      sum[static_cast<std::size_t>(t.outputs[k])] += sign * out[k];
    }
  }
  return BodyCoefficients::from_array(sum);
}

BuildupTerm parse_buildup_term(std::string_view csv, std::size_t axis_count, const std::string& name) {
  NamedGrid g = parse_grid_csv(csv, axis_count, name);
  BuildupTerm t;
  t.name = name;
  for (const auto& a : g.axis_names) t.axes.push_back(variable_named(a, name));
  for (const auto& o : g.output_names) t.outputs.push_back(coefficient_named(o, name));
  t.table = std::move(g.table);
  return t;
}

}  // namespace rotary::analysis

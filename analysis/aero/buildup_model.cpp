#include "analysis/aero/buildup_model.hpp"

#include <algorithm>
#include <array>

namespace rotary::analysis {
namespace {

FlowVariable variable_named(const std::string& name, const std::string& term) {
  // GTM's aileron table names its axis after the one surface it tested.
  if (name == "da_right_deg") return FlowVariable::da_deg;
  if (const auto v = flow_variable_from_name(name)) return *v;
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

std::vector<TableEnvelope> BuildupModel::envelope() const {
  std::vector<TableEnvelope> out;
  out.reserve(terms_.size());
  for (const auto& t : terms_) {
    TableEnvelope e{t.name, {}, std::nullopt};
    for (std::size_t d = 0; d < t.axes.size(); ++d) {
      const auto& grid = t.table.axis(d);
      double lo = grid.front(), hi = grid.back();
      // Evaluated at −δ and −β beyond the tabulated side: the union of both signs.
      if (t.mirror_when_positive && (t.axes[d] == *t.mirror_when_positive || t.axes[d] == FlowVariable::beta_deg)) {
        lo = std::min(lo, -hi);
        hi = std::max(hi, -grid.front());
      }
      e.axes.push_back({t.axes[d], lo, hi});
    }
    out.push_back(std::move(e));
  }
  return out;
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

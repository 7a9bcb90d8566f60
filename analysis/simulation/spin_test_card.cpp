#include "analysis/simulation/spin_test_card.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace rotary::analysis {
namespace {

using PhaseGetter = std::function<std::optional<double>(const PhaseMetrics&)>;

void add_oscillation(std::map<std::string, PhaseGetter>& g, const std::string& name, const std::string& unit,
                     Oscillation PhaseMetrics::*member) {
  g[name + "_mean_" + unit] = [member](const PhaseMetrics& p) { return std::optional((p.*member).mean); };
  g[name + "_min_" + unit] = [member](const PhaseMetrics& p) { return std::optional((p.*member).min); };
  g[name + "_max_" + unit] = [member](const PhaseMetrics& p) { return std::optional((p.*member).max); };
  g[name + "_amplitude_" + unit] = [member](const PhaseMetrics& p) { return std::optional((p.*member).amplitude); };
  g[name + "_period_s"] = [member](const PhaseMetrics& p) { return (p.*member).period_s; };
}

// An instrument's oscillation, measured only where the trace has the instrument.
void add_instrument(std::map<std::string, PhaseGetter>& g, const std::string& name, const std::string& unit,
                    std::optional<Oscillation> PhaseMetrics::*member) {
  const auto get = [member](double Oscillation::*field) {
    return [member, field](const PhaseMetrics& p) {
      return (p.*member) ? std::optional((*(p.*member)).*field) : std::nullopt;
    };
  };
  g[name + "_mean_" + unit] = get(&Oscillation::mean);
  g[name + "_min_" + unit] = get(&Oscillation::min);
  g[name + "_max_" + unit] = get(&Oscillation::max);
  g[name + "_amplitude_" + unit] = get(&Oscillation::amplitude);
}

const std::map<std::string, PhaseGetter>& phase_getters() {
  static const auto getters = [] {
    std::map<std::string, PhaseGetter> g;
    g["duration_s"] = [](const PhaseMetrics& p) { return std::optional(p.end_s - p.start_s); };
    g["turns"] = [](const PhaseMetrics& p) { return std::optional(std::abs(p.turns)); };
    g["seconds_per_turn"] = [](const PhaseMetrics& p) { return p.seconds_per_turn; };
    g["height_loss_m"] = [](const PhaseMetrics& p) { return std::optional(p.height_loss_m); };
    g["height_loss_per_turn_m"] = [](const PhaseMetrics& p) { return p.height_loss_per_turn_m; };
    g["turn_rate_deg_s"] = [](const PhaseMetrics& p) { return std::optional(std::abs(p.mean_turn_rate_deg_s)); };
    add_oscillation(g, "alpha", "deg", &PhaseMetrics::alpha_deg);
    add_oscillation(g, "beta", "deg", &PhaseMetrics::beta_deg);
    add_oscillation(g, "theta", "deg", &PhaseMetrics::theta_deg);
    add_oscillation(g, "phi", "deg", &PhaseMetrics::phi_deg);
    add_oscillation(g, "velocity", "m_s", &PhaseMetrics::velocity_m_s);
    add_oscillation(g, "turn_rate", "deg_s", &PhaseMetrics::turn_rate_deg_s);
    add_instrument(g, "aoa", "units", &PhaseMetrics::aoa_units);
    add_instrument(g, "ias", "kt", &PhaseMetrics::ias_kt);
    add_instrument(g, "turn_needle", "fraction", &PhaseMetrics::turn_needle);
    add_instrument(g, "load_factor", "g", &PhaseMetrics::load_factor);
    return g;
  }();
  return getters;
}

// turn_rate_change_deg_s and phi_amplitude_change_deg: the "recovery" phase (from the
// item's input on) against the developed spin before it, for an input that changes
// the spin rather than ending it (Table A2 item 9: forward elevator).
const std::vector<std::string> spin_quantities = {"kind",
                                                  "turns_to_recover",
                                                  "height_to_recover_m",
                                                  "seconds_to_recover",
                                                  "turn_rate_change_deg_s",
                                                  "phi_amplitude_change_deg",
                                                  "height_to_level_m",
                                                  "recovered"};

bool is_phase(const std::string& p) {
  return p == "entry" || p == "incipient" || p == "developed" || p == "recovery" || p == "pullout";
}

std::string path(std::size_t item, std::size_t check, const char* field) {
  return "items[" + std::to_string(item) + "].checks[" + std::to_string(check) + "]." + field;
}

CheckResult check_one(const CardCheck& c, const SpinMetrics& m, const std::string& phase) {
  CheckResult r{c, measure(m, phase, c.quantity), false, ""};
  // Figures read off held table edges say nothing about the aircraft.
  const auto* stretch = m.phase(phase);
  // The kind is the one figure that says so itself (beyond_data): it is checked as it is.
  const bool mostly_outside =
      phase == "spin" ? m.outside_s > 0.5 * m.duration_s : stretch != nullptr && stretch->beyond_data;
  if (mostly_outside && c.quantity != "kind") {
    r.why = "measured outside the aerodynamic data";
    return r;
  }
  if (std::holds_alternative<std::monostate>(r.measured)) {
    if (phase != "spin" && m.phase(phase) == nullptr) {
      r.why = "the simulation has no " + phase + " phase";
    } else if (c.quantity.find("recover") != std::string::npos) {
      r.why = "the spin did not recover";
    } else {
      r.why = "not measurable in this phase";
    }
    return r;
  }
  if (const auto* s = std::get_if<std::string>(&r.measured)) {
    r.passed = c.equals && *s == *c.equals;
    if (!r.passed) r.why = "is " + *s + ", not " + c.equals.value_or("?");
    return r;
  }
  const double v = std::get<double>(r.measured);
  if (c.min && v < *c.min) {
    r.why = "below the range";
  } else if (c.max && v > *c.max) {
    r.why = "above the range";
  } else {
    r.passed = true;
  }
  return r;
}

}  // namespace

const std::vector<std::string>& card_quantities(const std::string& phase) {
  static const std::vector<std::string> per_phase = [] {
    std::vector<std::string> v;
    for (const auto& [name, getter] : phase_getters()) v.push_back(name);
    return v;
  }();
  static const std::vector<std::string> none;
  if (phase == "spin") return spin_quantities;
  return is_phase(phase) ? per_phase : none;
}

void validate_card(const TestCard& card) {
  for (std::size_t i = 0; i < card.items.size(); ++i) {
    const auto& item = card.items[i];
    if (!is_phase(item.phase) && item.phase != "spin") {
      throw CardError("items[" + std::to_string(i) + "].phase",
                      "must be entry, incipient, developed, recovery, pullout or spin, not '" + item.phase + "'");
    }
    const auto& known = card_quantities(item.phase);
    for (std::size_t j = 0; j < item.checks.size(); ++j) {
      const auto& c = item.checks[j];
      if (std::find(known.begin(), known.end(), c.quantity) == known.end()) {
        throw CardError(path(i, j, "quantity"), "'" + c.quantity + "' is not a quantity of the " + item.phase +
                                                    " phase (see the card format in analysis/spin_test_card.hpp)");
      }
      const bool textual = c.quantity == "kind" || c.quantity == "recovered";
      if (textual && (c.min || c.max || !c.equals))
        throw CardError(path(i, j, "equals"), c.quantity + " is checked with equals");
      if (!textual && c.equals) throw CardError(path(i, j, "equals"), "a number is checked with min and max");
      if (!textual && !c.min && !c.max) throw CardError(path(i, j, "min"), "give min, max or both");
      if (c.min && c.max && *c.min > *c.max) throw CardError(path(i, j, "max"), "is below min");
      if (c.quantity == "kind" && *c.equals != "steady" && *c.equals != "oscillatory" && *c.equals != "none" &&
          *c.equals != "beyond_data") {
        throw CardError(path(i, j, "equals"), "must be steady, oscillatory, none or beyond_data");
      }
      if (c.quantity == "recovered" && *c.equals != "yes" && *c.equals != "no") {
        throw CardError(path(i, j, "equals"), "must be yes or no");
      }
    }
  }
}

Measured measure(const SpinMetrics& m, const std::string& phase, const std::string& quantity) {
  if (phase == "spin") {
    if (quantity == "kind") return std::string(spin_kind_name(m.kind));
    if (quantity == "recovered") return std::string(m.recovered_at_s ? "yes" : "no");
    std::optional<double> v;
    if (quantity == "turns_to_recover") v = m.turns_to_recover;
    if (quantity == "height_to_recover_m") v = m.height_to_recover_m;
    if (quantity == "seconds_to_recover") v = m.seconds_to_recover;
    if (quantity == "height_to_level_m") v = m.height_to_level_m;
    const auto* before = m.phase("developed");
    const auto* after = m.phase("recovery");
    if (before != nullptr && after != nullptr) {
      if (quantity == "turn_rate_change_deg_s") {
        v = std::abs(after->mean_turn_rate_deg_s) - std::abs(before->mean_turn_rate_deg_s);
      }
      if (quantity == "phi_amplitude_change_deg") v = after->phi_deg.amplitude - before->phi_deg.amplitude;
    }
    return v ? Measured(*v) : Measured(std::monostate{});
  }
  const auto* p = m.phase(phase);
  const auto& g = phase_getters();
  const auto it = g.find(quantity);
  if (p == nullptr || it == g.end()) return std::monostate{};
  const auto v = it->second(*p);
  return v ? Measured(*v) : Measured(std::monostate{});
}

CardResult evaluate_card(const TestCard& card, const SpinMetrics& metrics) {
  validate_card(card);
  CardResult out;
  out.name = card.name;
  out.passed = true;
  for (const auto& item : card.items) {
    ItemResult ir{item.id, item.test_item, item.phase, true, {}};
    for (const auto& c : item.checks) {
      ir.checks.push_back(check_one(c, metrics, item.phase));
      ir.passed = ir.passed && ir.checks.back().passed;
      ++(ir.checks.back().passed ? out.checks_passed : out.checks_failed);
    }
    out.passed = out.passed && ir.passed;
    out.items.push_back(std::move(ir));
  }
  return out;
}

}  // namespace rotary::analysis

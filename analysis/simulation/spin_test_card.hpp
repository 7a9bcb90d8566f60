#pragma once
// Seed 001's spin test cards (Tables A2 and A3) made checkable: each item names a
// maneuver phase, the control inputs, and the expected response as ranges of
// measured quantities; evaluated against a simulation's spin metrics, each check
// passes or fails with the measured value beside the expected range.
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "analysis/simulation/spin_metrics.hpp"

namespace rotary::analysis {

struct CardCheck {
  std::string quantity;               // e.g. "seconds_per_turn", "theta_min_deg", "kind"
  std::optional<double> min;          // inclusive
  std::optional<double> max;          // inclusive
  std::optional<std::string> equals;  // for "kind": steady, oscillatory or none
};

struct CardItem {
  std::string id;             // "2"
  std::string test_item;      // "Classic erect spin (to the right)"
  std::string phase;          // entry, incipient, developed, recovery, pullout, or spin (the whole)
  std::string control_input;  // as the card says it, e.g. "full pro-spin rudder, stick full aft"
  std::vector<CardCheck> checks;
};

struct TestCard {
  std::string name;
  std::string notes;
  std::vector<CardItem> items;
};

// A card that cannot be evaluated: names the item and check by index, as a JSON
// path ("items[1].checks[0].quantity").
class CardError : public std::invalid_argument {
 public:
  CardError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// The quantities a check may name, by phase ("spin" has kind and the recovery
// figures; the others the per-phase figures).
const std::vector<std::string>& card_quantities(const std::string& phase);
// Throws CardError for an unknown phase or quantity, a check with no expectation,
// min above max, or `equals` on a number.
void validate_card(const TestCard& card);

using Measured = std::variant<std::monostate, double, std::string>;  // monostate: not measured

struct CheckResult {
  CardCheck check;
  Measured measured;
  bool passed = false;
  std::string why;  // for a failure: "above the range", "the spin did not recover", …
};

struct ItemResult {
  std::string id;
  std::string test_item;
  std::string phase;
  bool passed = false;  // every check passed
  std::vector<CheckResult> checks;
};

struct CardResult {
  std::string name;
  bool passed = false;
  int checks_passed = 0;
  int checks_failed = 0;
  std::vector<ItemResult> items;
};

Measured measure(const SpinMetrics& m, const std::string& phase, const std::string& quantity);
CardResult evaluate_card(const TestCard& card, const SpinMetrics& metrics);

}  // namespace rotary::analysis

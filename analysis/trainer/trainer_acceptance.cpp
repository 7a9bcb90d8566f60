#include "analysis/trainer/trainer_acceptance.hpp"

#include <algorithm>
#include <cstdio>

#include "analysis/text/number_text.hpp"

namespace rotary::analysis {

void validate_trainer_card(const TrainerCard& c) {
  validate_card(c.card);
  if (c.item_flights.size() != c.card.items.size()) {
    throw CardError("items", "every item needs a flight");
  }
  for (std::size_t i = 0; i < c.item_flights.size(); ++i) {
    if (!c.flights.contains(c.item_flights[i])) {
      throw CardError("items[" + std::to_string(i) + "].flight", "no flight named '" + c.item_flights[i] + "'");
    }
  }
}

TrainerFlight fly_spec(const TrainerContext& ctx, const TrainerFlightSpec& spec, std::uint64_t seed) {
  TrainerFlightInputs in;
  in.context = ctx;
  in.context.loading = spec.loading;
  in.start = spec.start;
  in.seed = seed;
  in.script = spec.steps;
  in.duration_s = spec.duration_s;
  in.stop_after_recovery_s = spec.stop_after_recovery_s;
  return fly_trainer(in);
}

namespace {

void add(CheckAcrossSeeds& sum, const CheckResult& r, std::uint64_t seed) {
  if (const auto* v = std::get_if<double>(&r.measured)) {
    sum.measured_min = std::min(sum.measured_min.value_or(*v), *v);
    sum.measured_max = std::max(sum.measured_max.value_or(*v), *v);
  }
  if (r.passed) {
    ++sum.seeds_passed;
  } else if (sum.first_failure.empty()) {
    std::string value;
    if (const auto* v = std::get_if<double>(&r.measured)) {
      char text[32];
      std::snprintf(text, sizeof text, "%.4g", *v);  // a failure's figure, to read: four digits
      value = std::string(" (") + text + ")";
    }
    if (const auto* s = std::get_if<std::string>(&r.measured)) value = " (" + *s + ")";
    sum.first_failure = "seed " + std::to_string(seed) + ": " + r.why + value;
  }
}

}  // namespace

AcceptanceResult run_acceptance(const TrainerContext& ctx, const TrainerCard& card,
                                const std::vector<std::uint64_t>& seeds) {
  validate_trainer_card(card);
  AcceptanceResult out;
  out.card = card.card.name;
  out.seeds = seeds;
  out.not_checkable = card.not_checkable;
  for (std::size_t i = 0; i < card.card.items.size(); ++i) {
    const auto& item = card.card.items[i];
    ItemAcceptance a{item.id, item.test_item, item.phase, card.item_flights[i], false, 0, {}};
    for (const auto& c : item.checks) a.checks.push_back({c, 0, std::nullopt, std::nullopt, ""});
    out.items.push_back(std::move(a));
  }
  // Each flight once per seed, every item that uses it evaluated on it.
  for (const auto& [name, spec] : card.flights) {
    for (const auto seed : seeds) {
      const TrainerFlight f = fly_spec(ctx, spec, seed);
      ++out.flights_flown;
      out.frames += f.frames;
      const SpinMetrics m = trainer_metrics(f);
      for (std::size_t i = 0; i < card.card.items.size(); ++i) {
        if (card.item_flights[i] != name) continue;
        TestCard one{card.card.name, "", {card.card.items[i]}};
        const CardResult r = evaluate_card(one, m);
        auto& a = out.items[i];
        a.seeds_passed += r.passed ? 1 : 0;
        for (std::size_t j = 0; j < r.items.front().checks.size(); ++j)
          add(a.checks[j], r.items.front().checks[j], seed);
      }
    }
  }
  out.passed = true;
  for (auto& a : out.items) {
    a.passed = a.seeds_passed == static_cast<int>(seeds.size());
    out.passed = out.passed && a.passed;
  }
  return out;
}

}  // namespace rotary::analysis

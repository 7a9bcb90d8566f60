#pragma once
// A trainer's acceptance tests (issue 16; seed 001 "Testing the Simulation"): a card
// whose items each name a scripted flight; every flight is flown once per seed, every
// item's checks evaluated on its flight's spin metrics, and summed over the seeds.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/simulation/spin_test_card.hpp"
#include "analysis/trainer/trainer_flight.hpp"

namespace rotary::analysis {

// One scripted flight of a card: its start, loading, pilot and length.
struct TrainerFlightSpec {
  TrainerStart start;
  TrainerLoading loading;
  std::vector<ScriptStep> steps;
  double duration_s = 120.0;
  std::optional<double> stop_after_recovery_s = 20.0;
};

// A phrase of the tables no flight can check (a stick force, a buffet), and why.
struct NotCheckable {
  std::string item;
  std::string phrase;
  std::string why;
};

struct TrainerCard {
  TestCard card;
  std::vector<std::string> item_flights;  // per card item, the name of its flight
  std::map<std::string, TrainerFlightSpec> flights;
  std::vector<NotCheckable> not_checkable;
};

// Throws CardError naming the item whose flight is not in `flights`.
void validate_trainer_card(const TrainerCard& c);

struct CheckAcrossSeeds {
  CardCheck check;
  int seeds_passed = 0;
  std::optional<double> measured_min, measured_max;  // over the seeds, numbers only
  std::string first_failure;                         // "seed 7: above the range (4.2)"
};

struct ItemAcceptance {
  std::string id;
  std::string test_item;
  std::string phase;
  std::string flight;
  bool passed = false;  // every check passed for every seed
  int seeds_passed = 0;
  std::vector<CheckAcrossSeeds> checks;
};

struct AcceptanceResult {
  std::string card;
  bool passed = false;
  std::vector<std::uint64_t> seeds;
  std::vector<ItemAcceptance> items;
  std::vector<NotCheckable> not_checkable;
  std::size_t flights_flown = 0;
  std::size_t frames = 0;
};

// The flight of a spec with a seed (frame 1/60 s, output every 0.05 s).
TrainerFlight fly_spec(const TrainerContext& ctx, const TrainerFlightSpec& spec, std::uint64_t seed);

AcceptanceResult run_acceptance(const TrainerContext& ctx, const TrainerCard& card,
                                const std::vector<std::uint64_t>& seeds);

}  // namespace rotary::analysis

// The TA-4J parameters (data/trainers/ta4j.json) against Tables A2 and A3 (issue 16).
#include <gtest/gtest.h>

#include <boost/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "server/trainers/trainer_card_json.hpp"
#include "server/trainers/trainer_json.hpp"
#include "tests/unit/trainers/trainer_test_data.hpp"

namespace rotary::ta4j_acceptance {
namespace {

std::vector<std::uint64_t> seeds(int n) {
  std::vector<std::uint64_t> s;
  for (int i = 1; i <= n; ++i) s.push_back(static_cast<std::uint64_t>(i));
  return s;
}

void expect_passes(const std::string& card_file) {
  const auto doc = trainer_test::ta4j_document();
  const auto card = trainers::read_trainer_card(trainer_test::load_json(card_file));
  analysis::TrainerContext ctx;
  ctx.parameters = &doc.parameters;
  const auto r = analysis::run_acceptance(ctx, card, seeds(20));
  for (const auto& item : r.items) {
    for (const auto& c : item.checks) {
      EXPECT_EQ(c.seeds_passed, 20) << card_file << " item " << item.id << " " << c.check.quantity << " measured "
                                    << c.measured_min.value_or(-999) << ".." << c.measured_max.value_or(-999) << " "
                                    << c.first_failure;
    }
  }
  EXPECT_TRUE(r.passed);
}

TEST(Ta4jAcceptance, TableA2PassesForTwentySeeds) { expect_passes("data/cards/ta4j-table-a2.json"); }
TEST(Ta4jAcceptance, TableA3PassesForTwentySeeds) { expect_passes("data/cards/ta4j-table-a3.json"); }

}  // namespace
}  // namespace rotary::ta4j_acceptance

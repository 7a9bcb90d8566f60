// Spin test cards: each check passes or fails on the measured value; a card that
// names what cannot be measured is refused naming the item and check.
#include <gtest/gtest.h>

#include "analysis/simulation/spin_test_card.hpp"

using namespace rotary::analysis;

namespace {

SpinMetrics a_recovered_spin() {
  SpinMetrics m;
  m.kind = SpinKind::oscillatory;
  PhaseMetrics d;
  d.name = "developed";
  d.start_s = 10.0;
  d.end_s = 30.0;
  d.turns = 5.0;
  d.seconds_per_turn = 4.0;
  d.height_loss_per_turn_m = 120.0;
  d.theta_deg = {-30.0, -35.0, -25.0, 5.0, 2.5};
  d.alpha_deg = {80.0, 75.0, 85.0, 5.0, 2.5};
  PhaseMetrics r;
  r.name = "recovery";
  r.start_s = 30.0;
  r.end_s = 36.0;
  r.turns = 1.25;
  m.phases = {d, r};
  m.turns_to_recover = 1.25;
  m.height_to_recover_m = 400.0;
  return m;
}

CardItem item(std::string phase, std::vector<CardCheck> checks) {
  return {"1", "test", std::move(phase), "held", std::move(checks)};
}

}  // namespace

TEST(SpinTestCard, EachCheckPassesOrFailsWithItsMeasuredValue) {
  TestCard card{"card", "", {}};
  card.items.push_back(item("developed", {{"seconds_per_turn", 3.5, 4.0, std::nullopt},
                                          {"theta_min_deg", -35.0, -25.0, std::nullopt},
                                          {"height_loss_per_turn_m", 335.0, 457.0, std::nullopt},
                                          {"alpha_period_s", 2.0, 3.0, std::nullopt}}));
  card.items.push_back(item("spin", {{"kind", std::nullopt, std::nullopt, "oscillatory"},
                                     {"turns_to_recover", std::nullopt, 1.5, std::nullopt}}));
  const auto r = evaluate_card(card, a_recovered_spin());
  ASSERT_EQ(r.items.size(), 2u);
  const auto& c = r.items[0].checks;
  EXPECT_TRUE(c[0].passed);  // 4.0 on the upper edge: inclusive
  EXPECT_EQ(std::get<double>(c[0].measured), 4.0);
  EXPECT_TRUE(c[1].passed);
  EXPECT_FALSE(c[2].passed);
  EXPECT_EQ(c[2].why, "below the range");
  EXPECT_TRUE(c[3].passed);
  EXPECT_FALSE(r.items[0].passed);
  EXPECT_TRUE(r.items[1].passed);
  EXPECT_EQ(std::get<std::string>(r.items[1].checks[0].measured), "oscillatory");
  EXPECT_EQ(r.checks_passed, 5);
  EXPECT_EQ(r.checks_failed, 1);
  EXPECT_FALSE(r.passed);
}

TEST(SpinTestCard, WhatDidNotHappenFailsAndSaysWhy) {
  SpinMetrics none;
  none.kind = SpinKind::none;
  TestCard card{"card", "", {}};
  card.items.push_back(item("developed", {{"seconds_per_turn", 3.5, 4.0, std::nullopt}}));
  card.items.push_back(item(
      "spin", {{"turns_to_recover", std::nullopt, 1.5, std::nullopt}, {"kind", std::nullopt, std::nullopt, "steady"}}));
  const auto r = evaluate_card(card, none);
  EXPECT_EQ(r.items[0].checks[0].why, "the simulation has no developed phase");
  EXPECT_TRUE(std::holds_alternative<std::monostate>(r.items[0].checks[0].measured));
  EXPECT_EQ(r.items[1].checks[0].why, "the spin did not recover");
  EXPECT_EQ(r.items[1].checks[1].why, "is none, not steady");
  EXPECT_EQ(r.checks_passed, 0);
}

TEST(SpinTestCard, ACardThatCannotBeEvaluatedNamesItsField) {
  auto field_of = [](const TestCard& card) {
    try {
      validate_card(card);
    } catch (const CardError& e) {
      return e.field();
    }
    return std::string("valid");
  };
  TestCard card{"card", "", {item("developed", {{"seconds_per_turn", 3.5, 4.0, std::nullopt}})}};
  EXPECT_EQ(field_of(card), "valid");
  card.items.push_back(item("cruise", {}));
  EXPECT_EQ(field_of(card), "items[1].phase");
  card.items[1] =
      item("developed", {{"seconds_per_turn", 1.0, 2.0, std::nullopt}, {"fuel_kg", 1.0, 2.0, std::nullopt}});
  EXPECT_EQ(field_of(card), "items[1].checks[1].quantity");
  card.items[1] = item("developed", {{"turns", 3.0, 2.0, std::nullopt}});
  EXPECT_EQ(field_of(card), "items[1].checks[0].max");
  card.items[1] = item("developed", {{"turns", std::nullopt, std::nullopt, std::nullopt}});
  EXPECT_EQ(field_of(card), "items[1].checks[0].min");
  card.items[1] = item("spin", {{"kind", std::nullopt, std::nullopt, "flat"}});
  EXPECT_EQ(field_of(card), "items[1].checks[0].equals");
  card.items[1] = item("spin", {{"seconds_per_turn", 1.0, 2.0, std::nullopt}});  // a phase quantity
  EXPECT_EQ(field_of(card), "items[1].checks[0].quantity");
}

TEST(SpinTestCard, ACheckMeasuredMostlyOutsideTheDataFails) {
  SpinMetrics m = a_recovered_spin();
  m.phases[0].outside_s = 12.0;  // of the developed phase's 20 s
  m.phases[0].beyond_data = true;
  m.duration_s = 36.0;
  m.outside_s = 12.0;
  TestCard card{"c",
                "",
                {item("developed", {{"seconds_per_turn", 3.0, 5.0, std::nullopt}}),
                 item("spin", {{"turns_to_recover", std::nullopt, 2.0, std::nullopt}})}};
  const auto r = evaluate_card(card, m);
  ASSERT_EQ(r.items.size(), 2u);
  EXPECT_FALSE(r.items[0].checks[0].passed);  // 4 s per turn is in the range, but off held table edges
  EXPECT_EQ(r.items[0].checks[0].why, "measured outside the aerodynamic data");
  EXPECT_TRUE(r.items[1].checks[0].passed);  // the whole is a third outside: measured as it is

  // The kind says it itself: a card may expect beyond_data.
  m.kind = SpinKind::beyond_data;
  m.outside_s = 30.0;
  const auto k =
      evaluate_card(TestCard{"k", "", {item("spin", {{"kind", std::nullopt, std::nullopt, "beyond_data"}})}}, m);
  EXPECT_TRUE(k.passed) << k.items[0].checks[0].why;
}

// Component build-up: bases and increments, repeats and their uncertainty.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/buildup/buildup.hpp"

using namespace rotary::analysis;

namespace {

TestPoint point(double cx, double cm, std::optional<double> u = std::nullopt) {
  TestPoint p;
  p.coefficients = {cx, 0.1, -1.0, 0.01, cm, -0.02};
  p.lift_drag = {1.0 + cx, 0.2 + cm};
  if (u) p.uncertainty = std::array<double, coefficient_count>{*u, *u, *u, *u, *u, *u};
  return p;
}

}  // namespace

TEST(Buildup, EachConfigurationAddsToTheLargestOneBelowIt) {
  const std::vector<BuildupMember> m = {
      {4, "BWHV", {"B", "W", "H", "V"}},
      {1, "B", {"B"}},
      {3, "BWH", {"B", "W", "H"}},
      {2, "BW", {"B", "W"}},
      {5, "BWHV-rotary", {"B", "W", "H", "V"}},  // the same parts again: a peer, not a base
      {6, "BV", {"B", "V"}},
      {7, "odd", {}},  // no components stated: no build-up
  };
  const auto links = buildup_links(m);
  ASSERT_EQ(links.size(), m.size());
  EXPECT_FALSE(links[1].base);
  EXPECT_EQ(links[3].base, 1u);
  EXPECT_EQ(links[3].adds, "W");
  EXPECT_EQ(links[2].base, 3u);
  EXPECT_EQ(links[2].adds, "H");
  EXPECT_EQ(links[0].base, 2u);
  EXPECT_EQ(links[0].adds, "V");
  EXPECT_EQ(links[4].base, 2u);
  EXPECT_EQ(links[4].adds, "V");
  EXPECT_EQ(links[5].base, 1u);
  EXPECT_EQ(links[5].adds, "V");
  EXPECT_FALSE(links[6].base);
  EXPECT_TRUE(links[6].adds.empty());

  const auto order = buildup_order(m);
  const std::vector<std::size_t> expected = {6, 1, 3, 5, 2, 0, 4};  // no parts, B, BW, BV, BWH, BWHV 4, 5
  EXPECT_EQ(order, expected);
}

TEST(Buildup, AGapInTheBuildUpAddsSeveralComponents) {
  const std::vector<BuildupMember> m = {{1, "B", {"B"}}, {2, "BWHV", {"B", "W", "H", "V"}}};
  EXPECT_EQ(buildup_links(m)[1].adds, "WHV");
  const std::vector<BuildupMember> named = {{1, "body", {"Body"}}, {2, "body+strake", {"Body", "Strake", "Fin"}}};
  EXPECT_EQ(buildup_links(named)[1].adds, "Strake+Fin");
}

TEST(Buildup, TiesAmongBasesGoToTheLowestId) {
  const std::vector<BuildupMember> m = {{9, "B-2", {"B"}}, {3, "B", {"B"}}, {5, "BW", {"B", "W"}}};
  EXPECT_EQ(buildup_links(m)[2].base, 1u);
}

TEST(Buildup, RepeatsWithUncertaintyCombineAsIndependentMeasurements) {
  const std::vector<TestPoint> pts = {point(1.0, 0.1, 0.003), point(3.0, 0.3, 0.004)};
  const auto c = combine_repeats(pts);
  EXPECT_EQ(c.repeats, 2u);
  EXPECT_DOUBLE_EQ(c.coefficients.cx, 2.0);
  EXPECT_DOUBLE_EQ(c.coefficients.cm, 0.2);
  EXPECT_DOUBLE_EQ(c.lift_drag.c_lift, 3.0);
  ASSERT_TRUE(c.uncertainty);
  EXPECT_NEAR((*c.uncertainty)[0], 0.0025, 1e-15);  // √(0.003² + 0.004²) / 2
}

TEST(Buildup, RepeatsWithoutUncertaintyGiveTheStandardErrorOfTheirScatter) {
  const std::vector<TestPoint> pts = {point(1.0, 0.0), point(2.0, 0.0), point(3.0, 0.0)};
  const auto c = combine_repeats(pts);
  ASSERT_TRUE(c.uncertainty);
  EXPECT_NEAR((*c.uncertainty)[0], 1.0 / std::sqrt(3.0), 1e-15);  // s = 1, n = 3
  EXPECT_NEAR((*c.uncertainty)[4], 0.0, 1e-15);
  const std::vector<TestPoint> one = {point(1.0, 0.0)};
  EXPECT_FALSE(combine_repeats(one).uncertainty);
  const std::vector<TestPoint> mixed = {point(1.0, 0.0, 0.01), point(1.0, 0.0)};
  ASSERT_TRUE(combine_repeats(mixed).uncertainty);  // from the scatter, which is nil here
  EXPECT_EQ((*combine_repeats(mixed).uncertainty)[0], 0.0);
  EXPECT_THROW(combine_repeats(std::span<const TestPoint>{}), std::invalid_argument);
}

TEST(Buildup, AnIncrementIsTheDifferenceWithVariancesAdded) {
  const std::vector<TestPoint> with = {point(0.5, 0.25, 0.004)};
  const std::vector<TestPoint> base = {point(0.25, 0.5, 0.003)};
  const auto d = increment_over(combine_repeats(with), combine_repeats(base));
  EXPECT_DOUBLE_EQ(d.coefficients.cx, 0.25);
  EXPECT_DOUBLE_EQ(d.coefficients.cm, -0.25);
  EXPECT_DOUBLE_EQ(d.coefficients.cy, 0.0);
  EXPECT_DOUBLE_EQ(d.lift_drag.c_drag, -0.25);
  ASSERT_TRUE(d.uncertainty);
  EXPECT_NEAR((*d.uncertainty)[0], 0.005, 1e-15);
  const std::vector<TestPoint> bare = {point(0.25, 0.5)};
  EXPECT_FALSE(increment_over(combine_repeats(with), combine_repeats(bare)).uncertainty);
}

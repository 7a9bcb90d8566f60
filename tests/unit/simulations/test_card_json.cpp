// Spin test cards read from JSON: the shipped example parses; a bad card is a
// FieldError naming the field (the API answers it 422).
#include <gtest/gtest.h>

#include <boost/json/parse.hpp>

#include "server/json/input_error.hpp"
#include "server/simulations/card_json.hpp"
#include "tests/support/test_paths.hpp"

using namespace rotary;

namespace {

std::string field_of(const std::string& text) {
  try {
    simulations::read_test_card(boost::json::parse(text));
  } catch (const json::FieldError& e) {
    return e.field();
  }
  return "valid";
}

}  // namespace

TEST(CardJson, TheShippedGtmCardParses) {
  const auto card = simulations::read_test_card(boost::json::parse(
      test::read_text(std::filesystem::path(ROTARY_SOURCE_DIR) / "data/cards/gtm-t2-spin-right.json")));
  ASSERT_EQ(card.items.size(), 3u);
  EXPECT_EQ(card.items[1].phase, "developed");
  EXPECT_EQ(card.items[1].checks.at(0).quantity, "seconds_per_turn");
  EXPECT_EQ(card.items[2].checks.at(0).equals, "oscillatory");
}

TEST(CardJson, BadCardsNameTheField) {
  const std::string ok_item = R"({"test_item":"t","phase":"developed","checks":[{"quantity":"turns","min":1}]})";
  EXPECT_EQ(field_of(R"({"name":"c","items":[)" + ok_item + "]}"), "valid");
  EXPECT_EQ(field_of(R"({"items":[)" + ok_item + "]}"), "name");
  EXPECT_EQ(field_of(R"({"name":"c","items":[]})"), "items");
  EXPECT_EQ(field_of(R"({"name":"c","items":[)" + ok_item +
                     R"(,{"test_item":"t","phase":"developed","checks":[{"quantity":"turns","min":"x"}]}]})"),
            "items[1].checks[0].min");
  EXPECT_EQ(
      field_of(
          R"({"name":"c","items":[{"test_item":"t","phase":"developed","checks":[{"quantity":"turnz","min":1}]}]})"),
      "items[0].checks[0].quantity");
  EXPECT_EQ(
      field_of(
          R"({"name":"c","items":[{"test_item":"t","phase":"developed","checks":[{"quantity":"turns","min":1,"maxx":2}]}]})"),
      "items[0].checks[0].maxx");
  EXPECT_EQ(field_of(R"({"name":"c","items":[{"test_item":"t","phase":"developed"}]})"), "items[0].checks");
}

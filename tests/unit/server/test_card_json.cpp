// Spin test cards read from JSON: the shipped example parses; a bad card is a 422
// naming the field.
#include <gtest/gtest.h>

#include <boost/json/parse.hpp>

#include "server/api/card_json.hpp"
#include "server/api/problem.hpp"
#include "tests/support/test_paths.hpp"

using namespace rotary;

namespace {

std::string field_of(const std::string& json) {
  try {
    api::read_test_card(boost::json::parse(json));
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.status(), 422) << e.what();
    return std::string(e.extra().at("field").as_string());
  }
  return "valid";
}

}  // namespace

TEST(CardJson, TheShippedTableA2CardParses) {
  const auto card = api::read_test_card(
      boost::json::parse(test::read_text(std::filesystem::path(ROTARY_SOURCE_DIR) / "data/cards/ta4j-table-a2.json")));
  ASSERT_EQ(card.items.size(), 3u);
  EXPECT_EQ(card.items[1].phase, "developed");
  EXPECT_EQ(card.items[1].checks.at(4).quantity, "seconds_per_turn");
  EXPECT_EQ(*card.items[1].checks.at(4).min, 3.5);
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

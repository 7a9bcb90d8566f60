// Reading JSON input (where a document stops being JSON, which member is wrong) and
// writing JSON text (shortest round-trip numbers).
#include <gtest/gtest.h>

#include <string>

#include "server/json/field_reader.hpp"
#include "server/json/json_text.hpp"

using namespace rotary::json;

TEST(JsonInput, MalformedJsonNamesLineAndColumn) {
  try {
    parse_json_text("{\n  \"name\": \"x\",\n  \"span\": ]\n}");
    FAIL();
  } catch (const SyntaxError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 11);
    EXPECT_NE(std::string(e.what()).find("line 3, column 11"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_json_text("{\"a\": 1"), SyntaxError);     // truncated
  EXPECT_THROW(parse_json_text("{\"a\": 1} x"), SyntaxError);  // trailing garbage
  EXPECT_THROW(parse_json_text(""), SyntaxError);
}

TEST(JsonInput, FieldErrorsNameTheFullPath) {
  const auto v = parse_json_text(R"({"reference": {"span_m": "wide", "extra": 1}})");
  FieldReader top(v, "");
  FieldReader ref = top.object("reference");
  try {
    ref.number("span_m");
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "reference.span_m");
  }
  try {
    ref.number("area_m2");
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "reference.area_m2");
    EXPECT_NE(std::string(e.what()).find("required"), std::string::npos);
  }
  try {
    ref.finish();
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "reference.extra");
  }
}

TEST(JsonInput, HugeNumbersAreNotFinite) {
  // Boost.JSON reads 1e999 as infinity; the field reader must not let it through.
  boost::json::value v;
  try {
    v = parse_json_text(R"({"x": 1e999})");
  } catch (const SyntaxError&) {
    return;  // also acceptable: refused as malformed
  }
  FieldReader r(v, "");
  EXPECT_THROW(r.number("x"), FieldError);
}

TEST(JsonText, WritesShortestNumbersAndEscapes) {
  const boost::json::object o{
      {"a", 0.0},     {"b", 2.08751424},       {"c", -1e-7}, {"s", "q\"\n\x01"},
      {"n", nullptr}, {"i", std::int64_t{-3}}, {"t", true},  {"arr", boost::json::array{1.5, "x"}}};
  EXPECT_EQ(to_json_text(o),
            R"({"a":0.0,"b":2.08751424,"c":-1e-07,"s":"q\"\n\u0001","n":null,"i":-3,"t":true,"arr":[1.5,"x"]})");
  // What we write parses back to the same doubles.
  const auto back = parse_json_text(to_json_text(o));
  EXPECT_EQ(back.at("b").as_double(), 2.08751424);
  EXPECT_EQ(back.at("c").as_double(), -1e-7);
}

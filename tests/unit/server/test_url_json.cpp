#include <gtest/gtest.h>

#include "server/api/json_input.hpp"
#include "server/api/problem.hpp"
#include "server/api/url.hpp"
#include "server/json/json_text.hpp"

using namespace rotary::api;

TEST(Url, SplitsAndDecodesPathAndQuery) {
  const auto t = parse_target("/api/v1/aircraft/3/import?config=B%2BW&label=run+one.csv&flag");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->path, "/api/v1/aircraft/3/import");
  EXPECT_EQ(t->param("config"), "B+W");
  EXPECT_EQ(t->param("label"), "run one.csv");
  EXPECT_EQ(t->param("flag"), "");
  EXPECT_FALSE(t->param("other"));
}

TEST(Url, RejectsBadTargets) {
  EXPECT_FALSE(parse_target("api/v1"));
  EXPECT_FALSE(parse_target("/a%zz"));
  EXPECT_FALSE(parse_target("/a%2"));
  EXPECT_FALSE(parse_target("/a%00b"));
  EXPECT_FALSE(parse_target("http://host/api"));
}

TEST(Url, Segments) {
  EXPECT_EQ(path_segments("/api/v1/x/"), (std::vector<std::string_view>{"api", "v1", "x"}));
  EXPECT_TRUE(path_segments("/").empty());
}

TEST(JsonInput, MalformedJsonGives400WithLineAndColumn) {
  try {
    parse_json_text("{\n  \"name\": \"x\",\n  \"span\": ]\n}");
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_EQ(e.extra().at("line").as_int64(), 3);
    EXPECT_EQ(e.extra().at("column").as_int64(), 11);
  }
  EXPECT_THROW(parse_json_text("{\"a\": 1"), ApiError);     // truncated
  EXPECT_THROW(parse_json_text("{\"a\": 1} x"), ApiError);  // trailing garbage
  EXPECT_THROW(parse_json_text(""), ApiError);
}

TEST(JsonInput, FieldErrorsNameTheFullPath) {
  const auto v = parse_json_text(R"({"reference": {"span_m": "wide", "extra": 1}})");
  FieldReader top(v, "");
  FieldReader ref = top.object("reference");
  try {
    ref.number("span_m");
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_EQ(e.extra().at("field").as_string(), "reference.span_m");
  }
  try {
    ref.number("area_m2");
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.extra().at("field").as_string(), "reference.area_m2");
    EXPECT_NE(std::string(e.what()).find("required"), std::string::npos);
  }
  try {
    ref.finish();
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.extra().at("field").as_string(), "reference.extra");
  }
}

TEST(JsonInput, HugeNumbersAreNotFinite) {
  // Boost.JSON reads 1e999 as infinity; the field reader must not let it through.
  boost::json::value v;
  try {
    v = parse_json_text(R"({"x": 1e999})");
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 400);  // also acceptable: refused as malformed
    return;
  }
  FieldReader r(v, "");
  EXPECT_THROW(r.number("x"), ApiError);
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

#include <gtest/gtest.h>

#include "server/api/url.hpp"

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

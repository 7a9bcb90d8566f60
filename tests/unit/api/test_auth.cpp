#include <gtest/gtest.h>

#include <set>

#include "server/api/auth.hpp"

using namespace rotary::api;
using rotary::store::Role;
using rotary::store::TokenRecord;

TEST(Auth, Sha256MatchesTheStandardVectors) {
  // FIPS 180-2 examples.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Auth, TokensAreLongRandomAndDistinct) {
  std::set<std::string> seen;
  for (int i = 0; i < 200; ++i) {
    const std::string t = generate_token();
    ASSERT_EQ(t.size(), 4u + 64u);
    ASSERT_TRUE(t.starts_with("rty_"));
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 200u);
}

TEST(Auth, RegistryKnowsOnlyActiveTokens) {
  const std::string a = generate_token();
  const std::string b = generate_token();
  TokenRegistry reg;
  reg.replace({TokenRecord{1, "ops", Role::operator_, sha256_hex(a), "", std::nullopt},
               TokenRecord{2, "old", Role::admin, sha256_hex(b), "", std::string("2026-01-01")}});
  const auto p = reg.authenticate(a);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->token_id, 1);
  EXPECT_EQ(p->role, Role::operator_);
  EXPECT_FALSE(reg.authenticate(b));  // revoked
  EXPECT_FALSE(reg.authenticate(a.substr(0, a.size() - 1)));
  EXPECT_FALSE(reg.authenticate(""));
  EXPECT_FALSE(reg.authenticate(sha256_hex(a)));  // the hash itself is not a token
  EXPECT_EQ(reg.size(), 1u);
}

TEST(Auth, BearerHeaderParsing) {
  EXPECT_EQ(bearer_token(std::string_view("Bearer abc")), "abc");
  EXPECT_EQ(bearer_token(std::string_view("bearer   abc  ")), "abc");
  EXPECT_FALSE(bearer_token(std::string_view("Basic abc")));
  EXPECT_FALSE(bearer_token(std::string_view("Bearer ")));
  EXPECT_FALSE(bearer_token(std::nullopt));
}

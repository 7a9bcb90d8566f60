// The rigs' challenge and response: known answers computed with Python's hmac and
// hashlib (an implementation independent of OpenSSL's), and what must not verify.
#include <gtest/gtest.h>

#include <set>

#include "acquisition/rig_auth.hpp"

using namespace rotary::acquisition;

namespace {

const std::string secret = "rrs_0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";

Digest counting_nonce() {
  Digest n{};
  for (std::size_t i = 0; i < n.size(); ++i) n[i] = static_cast<std::uint8_t>(i);
  return n;
}

}  // namespace

TEST(RigAuth, StoredKeyAndProofMatchAnIndependentImplementation) {
  // python3: K = hmac(secret, b"Rotary rig client key", sha256); S = sha256(K);
  // P = K xor hmac(S, b"rotary-rig-auth-1\0tunnel-a\0" + bytes(range(32)), sha256)
  EXPECT_EQ(stored_key_hex(secret), "63262f85c9280c5d2dd18d9e45ddfeea0c68c998d454b8d3a75b8840e9236d24");
  EXPECT_EQ(to_hex(rig_proof(secret, "tunnel-a", counting_nonce())),
            "6955c71df22ff03b913d17031b8c0fe3e33dea7f60dac79de7c11b4d7ea3df99");
}

TEST(RigAuth, OnlyTheRightSecretRigAndNonceVerify) {
  const Digest stored = stored_key(secret);
  const Digest nonce = counting_nonce();
  const Digest proof = rig_proof(secret, "tunnel-a", nonce);
  EXPECT_TRUE(verify_rig_proof(stored, "tunnel-a", nonce, proof));
  EXPECT_FALSE(verify_rig_proof(stored, "tunnel-b", nonce, proof)) << "another rig's name";
  Digest other_nonce = nonce;
  other_nonce[31] ^= 1;
  EXPECT_FALSE(verify_rig_proof(stored, "tunnel-a", other_nonce, proof)) << "a proof replayed on another connection";
  for (std::size_t bit = 0; bit < 256; bit += 37) {
    Digest flipped = proof;
    flipped[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_FALSE(verify_rig_proof(stored, "tunnel-a", nonce, flipped)) << "bit " << bit;
  }
  const std::string other = generate_rig_secret();
  EXPECT_FALSE(verify_rig_proof(stored, "tunnel-a", nonce, rig_proof(other, "tunnel-a", nonce)));
  // Knowing the stored key (a stolen database) is not knowing the client key: a
  // proof made as if the stored key were the secret fails.
  EXPECT_FALSE(verify_rig_proof(stored, "tunnel-a", nonce, rig_proof(to_hex(stored), "tunnel-a", nonce)));
}

TEST(RigAuth, SecretsAndNoncesAreFreshAndSecretsParseStrictly) {
  std::set<std::string> seen;
  for (int i = 0; i < 32; ++i) {
    const auto s = generate_rig_secret();
    EXPECT_EQ(parse_rig_secret(s), s);
    seen.insert(s);
    seen.insert(to_hex(random_nonce()));
  }
  EXPECT_EQ(seen.size(), 64u);
  EXPECT_EQ(parse_rig_secret("  " + secret + "\n"), secret) << "a file's newline is not part of it";
  for (const std::string& bad :
       {std::string(""), secret.substr(1), secret + "0", "rty_" + secret.substr(4), "rrs_" + std::string(64, 'G')}) {
    EXPECT_THROW(parse_rig_secret(bad), std::invalid_argument) << bad;
  }
  const auto back = digest_from_hex(stored_key_hex(secret));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, stored_key(secret));
  EXPECT_FALSE(digest_from_hex("zz").has_value());
}

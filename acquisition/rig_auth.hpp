#pragma once
// How a rig proves who it is without its secret crossing the wire, and without the
// daemon keeping anything that would let a thief of its database pass for the rig.
// The scheme is SCRAM's (RFC 5802) with a high-entropy secret instead of a password,
// so no salt or iteration count:
//
//   client key  K = HMAC-SHA-256(secret, "Rotary rig client key")
//   stored key  S = SHA-256(K)                      (all the daemon keeps)
//   message     M = "rotary-rig-auth-1" 0x00 rig id 0x00 nonce
//   proof       P = K xor HMAC-SHA-256(S, M)        (what the rig sends)
//
// The daemon recovers K' = P xor HMAC-SHA-256(S, M) and accepts when SHA-256(K') = S.
// A fresh 32-byte nonce in every welcome makes a recorded proof worthless.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rotary::acquisition {

using Digest = std::array<std::uint8_t, 32>;

// A new rig secret: "rrs_" and 64 hex characters (256 random bits from the OS).
std::string generate_rig_secret();
// Reads a secret as a file holds it (surrounding white space dropped); throws
// std::invalid_argument naming what is wrong with it.
std::string parse_rig_secret(std::string_view text);

Digest stored_key(std::string_view secret);
std::string stored_key_hex(std::string_view secret);

// The digests and random bytes beneath (OpenSSL's), also what the API tokens use.
Digest sha256(std::string_view data);
std::optional<Digest> digest_from_hex(std::string_view hex);  // 64 lower-case hex characters

Digest random_nonce();
Digest rig_proof(std::string_view secret, std::string_view rig_id, const Digest& nonce);
// Constant time in the proof.
bool verify_rig_proof(const Digest& stored, std::string_view rig_id, const Digest& nonce, const Digest& proof);

std::string to_hex(const Digest& d);

}  // namespace rotary::acquisition

#include "acquisition/rig_auth.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/rand.h>

#include <cctype>
#include <stdexcept>

namespace rotary::acquisition {
namespace {

constexpr std::string_view secret_prefix = "rrs_";
constexpr std::size_t secret_hex_chars = 64;

Digest hmac_sha256(std::string_view key, std::string_view message) {
  Digest out{};
  unsigned int len = 0;
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
           reinterpret_cast<const unsigned char*>(message.data()), message.size(), out.data(), &len) == nullptr ||
      len != out.size()) {
    throw std::runtime_error("HMAC-SHA-256 failed");
  }
  return out;
}

std::string_view as_text(const Digest& d) { return {reinterpret_cast<const char*>(d.data()), d.size()}; }

Digest client_key(std::string_view secret) { return hmac_sha256(secret, "Rotary rig client key"); }

Digest signature(const Digest& stored, std::string_view rig_id, const Digest& nonce) {
  std::string message = "rotary-rig-auth-1";
  message.push_back('\0');
  message.append(rig_id);
  message.push_back('\0');
  message.append(as_text(nonce));
  return hmac_sha256(as_text(stored), message);
}

Digest exclusive_or(const Digest& a, const Digest& b) {
  Digest out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::uint8_t>(a[i] ^ b[i]);
  return out;
}

}  // namespace

Digest sha256(std::string_view data) {
  Digest out{};
  unsigned int len = 0;
  if (EVP_Digest(data.data(), data.size(), out.data(), &len, EVP_sha256(), nullptr) != 1 || len != out.size()) {
    throw std::runtime_error("SHA-256 failed");
  }
  return out;
}

std::string to_hex(const Digest& d) {
  static constexpr char digits[] = "0123456789abcdef";
  std::string s(d.size() * 2, '0');
  for (std::size_t i = 0; i < d.size(); ++i) {
    s[2 * i] = digits[d[i] >> 4];
    s[2 * i + 1] = digits[d[i] & 0xf];
  }
  return s;
}

std::optional<Digest> digest_from_hex(std::string_view hex) {
  if (hex.size() != 64) return std::nullopt;
  Digest out{};
  for (std::size_t i = 0; i < hex.size(); ++i) {
    const char c = hex[i];
    int v = -1;
    if (c >= '0' && c <= '9') v = c - '0';
    if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
    if (v < 0) return std::nullopt;
    out[i / 2] = static_cast<std::uint8_t>(out[i / 2] * 16 + v);
  }
  return out;
}

std::string generate_rig_secret() { return std::string(secret_prefix) + to_hex(random_nonce()); }

std::string parse_rig_secret(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  if (text.substr(0, secret_prefix.size()) != secret_prefix || text.size() != secret_prefix.size() + secret_hex_chars ||
      !digest_from_hex(text.substr(secret_prefix.size()))) {
    throw std::invalid_argument(
        "a rig secret is 'rrs_' and 64 lower-case hex characters, as POST /api/v1/rigs gave it");
  }
  return std::string(text);
}

Digest stored_key(std::string_view secret) { return sha256(as_text(client_key(secret))); }

std::string stored_key_hex(std::string_view secret) { return to_hex(stored_key(secret)); }

Digest random_nonce() {
  Digest d{};
  if (RAND_bytes(d.data(), static_cast<int>(d.size())) != 1) throw std::runtime_error("the OS gave no random bytes");
  return d;
}

Digest rig_proof(std::string_view secret, std::string_view rig_id, const Digest& nonce) {
  return exclusive_or(client_key(secret), signature(stored_key(secret), rig_id, nonce));
}

bool verify_rig_proof(const Digest& stored, std::string_view rig_id, const Digest& nonce, const Digest& proof) {
  const Digest recovered = exclusive_or(proof, signature(stored, rig_id, nonce));
  const Digest check = sha256(as_text(recovered));
  return CRYPTO_memcmp(check.data(), stored.data(), stored.size()) == 0;
}

}  // namespace rotary::acquisition

#include "server/api/auth.hpp"

#include <openssl/crypto.h>

#include <mutex>

#include "acquisition/rig_auth.hpp"

namespace rotary::api {

// One SHA-256, hex and random source for tokens and rig secrets alike.
using acquisition::sha256;

std::string sha256_hex(std::string_view data) { return acquisition::to_hex(sha256(data)); }

std::string generate_token() { return "rty_" + acquisition::to_hex(acquisition::random_nonce()); }

void TokenRegistry::replace(const std::vector<store::TokenRecord>& active) {
  std::vector<Entry> next;
  for (const auto& t : active) {
    if (t.revoked_at) continue;
    if (auto d = acquisition::digest_from_hex(t.sha256_hex)) next.push_back({*d, {t.id, t.role, t.name}});
  }
  std::unique_lock lock(mutex_);
  entries_ = std::move(next);
}

void TokenRegistry::reload(const std::function<std::vector<store::TokenRecord>()>& fetch) {
  std::lock_guard lock(reload_mutex_);
  replace(fetch());
}

std::optional<Principal> TokenRegistry::authenticate(std::string_view token) const {
  if (token.empty() || token.size() > 512) return std::nullopt;
  const auto digest = sha256(token);
  std::shared_lock lock(mutex_);
  const Entry* match = nullptr;
  // Every entry is compared, in constant time, whatever matched before.
  for (const auto& e : entries_) {
    if (CRYPTO_memcmp(e.digest.data(), digest.data(), digest.size()) == 0) match = &e;
  }
  if (match == nullptr) return std::nullopt;
  return match->principal;
}

std::size_t TokenRegistry::size() const {
  std::shared_lock lock(mutex_);
  return entries_.size();
}

std::optional<std::string_view> bearer_token(std::optional<std::string_view> authorization) {
  if (!authorization) return std::nullopt;
  std::string_view v = *authorization;
  constexpr std::string_view scheme = "bearer ";
  if (v.size() <= scheme.size()) return std::nullopt;
  for (std::size_t i = 0; i < scheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(v[i])) != scheme[i]) return std::nullopt;
  }
  v.remove_prefix(scheme.size());
  while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
  while (!v.empty() && v.back() == ' ') v.remove_suffix(1);
  if (v.empty()) return std::nullopt;
  return v;
}

}  // namespace rotary::api

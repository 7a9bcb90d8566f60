#pragma once
// Bearer tokens: generated from the OS's CSPRNG, stored only as SHA-256, checked in
// constant time against every active token so timing says nothing about any of them.
#include <array>
#include <functional>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <vector>

#include "server/store/records.hpp"

namespace rotary::api {

std::string sha256_hex(std::string_view data);
std::string generate_token();  // "rty_" + 64 hex characters (256 random bits)

struct Principal {
  store::Id token_id = 0;
  store::Role role = store::Role::engineer;
  std::string name;
};

class TokenRegistry {
 public:
  void replace(const std::vector<store::TokenRecord>& active);
  // Reads the active tokens with `fetch` and installs them, one reload at a time, so
  // that an older list can never overwrite a newer one.
  void reload(const std::function<std::vector<store::TokenRecord>()>& fetch);
  [[nodiscard]] std::optional<Principal> authenticate(std::string_view token) const;
  [[nodiscard]] std::size_t size() const;

 private:
  struct Entry {
    std::array<unsigned char, 32> digest{};
    Principal principal;
  };
  std::mutex reload_mutex_;
  mutable std::shared_mutex mutex_;
  std::vector<Entry> entries_;
};

// The token in "Authorization: Bearer <token>", if that is what the header holds.
std::optional<std::string_view> bearer_token(std::optional<std::string_view> authorization);

}  // namespace rotary::api

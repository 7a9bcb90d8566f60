#pragma once
// Request targets: path and query, percent-decoded.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rotary::api {

struct Target {
  std::string path;  // decoded
  std::vector<std::pair<std::string, std::string>> query;

  [[nodiscard]] std::optional<std::string_view> param(std::string_view name) const;
};

// nullopt for a target that is not origin-form or has bad percent-encoding.
std::optional<Target> parse_target(std::string_view target);

// Splits "/a/b/c" into {"a","b","c"}; a trailing slash is ignored.
std::vector<std::string_view> path_segments(std::string_view path);

}  // namespace rotary::api

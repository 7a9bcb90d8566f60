#include "server/api/http_types.hpp"

#include <algorithm>
#include <array>

namespace rotary::api {
namespace {

constexpr std::array<std::pair<std::string_view, Method>, 7> methods = {{{"GET", Method::get},
                                                                         {"HEAD", Method::head},
                                                                         {"POST", Method::post},
                                                                         {"PUT", Method::put},
                                                                         {"PATCH", Method::patch},
                                                                         {"DELETE", Method::delete_},
                                                                         {"OPTIONS", Method::options}}};

}  // namespace

Method method_from_name(std::string_view name) {
  for (auto [n, m] : methods) {
    if (n == name) return m;
  }
  return Method::other;
}

std::string_view method_name(Method m) {
  for (auto [n, mm] : methods) {
    if (mm == m) return n;
  }
  return "OTHER";
}

std::optional<std::string_view> Request::header(std::string_view lower_name) const {
  const auto it = std::find_if(headers.begin(), headers.end(), [&](const Header& h) { return h.name == lower_name; });
  if (it == headers.end()) return std::nullopt;
  return std::string_view(it->value);
}

}  // namespace rotary::api

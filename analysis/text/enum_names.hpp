#pragma once
// The names of an enumeration's values in one table, read both ways: the text an
// enum has in JSON, in the database, in a message, written once per enum instead of
// a switch to the text and a chain of comparisons back.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace rotary::analysis {

template <class E, std::size_t N>
class EnumNames {
 public:
  using Entry = std::pair<E, std::string_view>;
  constexpr explicit EnumNames(std::array<Entry, N> entries) : entries_(entries) {}

  // Every value must be in the table; one that is not has the name "?".
  [[nodiscard]] constexpr std::string_view name(E value) const {
    for (const auto& [v, text] : entries_) {
      if (v == value) return text;
    }
    return "?";
  }
  [[nodiscard]] constexpr std::optional<E> value(std::string_view text) const {
    for (const auto& [v, t] : entries_) {
      if (t == text) return v;
    }
    return std::nullopt;
  }
  [[nodiscard]] constexpr const std::array<Entry, N>& entries() const { return entries_; }

 private:
  std::array<Entry, N> entries_;
};

}  // namespace rotary::analysis

#include "analysis/text/number_text.hpp"

#include <array>
#include <charconv>
#include <system_error>

namespace rotary::analysis {

void append_shortest(std::string& out, double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), res.ptr);
}

std::string format_shortest(double v) {
  std::string s;
  append_shortest(s, v);
  return s;
}

std::optional<double> parse_double(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+' || text.front() == ' ') return std::nullopt;
  double v = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  // Out-of-range magnitudes (1e999) are reported as such by from_chars: not a number here.
  if (res.ec != std::errc{} || res.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

}  // namespace rotary::analysis

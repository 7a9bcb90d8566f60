#pragma once
// JSON text for responses. Boost.JSON 1.81 prints every double in exponent form
// ("0E0", "2.08751424E0"); this writes the shortest round-trip form instead ("0",
// "2.08751424"), which people read and every parser reads back to the same double.
#include <boost/json/value.hpp>

#include <optional>
#include <string>

namespace rotary::json {

void append_json(std::string& out, const boost::json::value& v);
std::string to_json_text(const boost::json::value& v);

// The value, or null for an empty optional (a member that is absent says so).
template <class T>
boost::json::value or_null(const std::optional<T>& v) {
  return v ? boost::json::value(*v) : boost::json::value(nullptr);
}

}  // namespace rotary::json

#pragma once
// Reading JSON input member by member: a syntax error is a SyntaxError with line and
// column; a missing, mistyped, non-finite or unknown member a FieldError naming its
// path ("reference.span_m").
#include <boost/json/value.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/json/input_error.hpp"

namespace rotary::json {

// One JSON value, blanks around it allowed, nothing after it.
boost::json::value parse_json_text(std::string_view text);

class FieldReader {
 public:
  // `path` names this object in error messages ("" at the top level).
  FieldReader(const boost::json::value& v, std::string path);
  // The reader keeps a pointer into the value: a temporary would dangle.
  FieldReader(boost::json::value&& v, std::string path) = delete;

  [[nodiscard]] bool has(std::string_view key) const;
  double number(std::string_view key);
  std::optional<double> optional_number(std::string_view key);
  std::int64_t integer(std::string_view key);
  std::optional<std::int64_t> optional_integer(std::string_view key);
  std::string string(std::string_view key);  // non-empty
  std::optional<std::string> optional_string(std::string_view key);
  std::vector<std::string> string_array(std::string_view key);
  // A non-empty array of finite numbers; errors name the element ("matrix.alpha_deg[2]").
  std::vector<double> number_array(std::string_view key, std::size_t max_size);
  FieldReader object(std::string_view key);
  const boost::json::value* optional_value(std::string_view key);
  // Rejects any member not read so far: a typo must not pass for a default.
  void finish() const;

  [[nodiscard]] std::string path_of(std::string_view key) const;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  const boost::json::value& required(std::string_view key);
  const boost::json::object* object_;
  std::string path_;
  std::vector<std::string> seen_;
};

}  // namespace rotary::json

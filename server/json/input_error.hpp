#pragma once
// What is wrong with a JSON document someone sent, said so that they can find it:
// where the text stops being JSON, or which member is missing, mistyped or out of
// range. The API answers these as problem+json (400 with line and column, 422 with
// the field); anything else reading input may use them as well.
#include <stdexcept>
#include <string>

namespace rotary::json {

// Not JSON at all: 1-based line and column of the fault.
class SyntaxError : public std::invalid_argument {
 public:
  SyntaxError(int line, int column, const std::string& message)
      : std::invalid_argument(message), line_(line), column_(column) {}
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }

 private:
  int line_;
  int column_;
};

// A member by its path ("reference.span_m", "controls[2].t_s"); what() is
// "<field>: <message>".
class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace rotary::json

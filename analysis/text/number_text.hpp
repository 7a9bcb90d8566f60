#pragma once
// Numbers to and from text without locale surprises: shortest round-trip output and
// strict parsing (the whole field must be the number).
#include <optional>
#include <string>
#include <string_view>

namespace rotary::analysis {

// Shortest text that reads back as the same double ("0.836156", "-0", "1e-05").
void append_shortest(std::string& out, double v);
std::string format_shortest(double v);

// Parses a decimal floating-point number, allowing a leading '+'. Returns nullopt when
// the text is not exactly one number. "nan" and "inf" parse (callers reject them with
// a value error, which is more helpful than a syntax error).
std::optional<double> parse_double(std::string_view text);

}  // namespace rotary::analysis

#include "server/json/field_reader.hpp"

#include <boost/json/stream_parser.hpp>

#include <algorithm>
#include <cmath>

namespace rotary::json {
namespace {

// 1-based line and column of a byte offset.
std::pair<int, int> position_of(std::string_view text, std::size_t offset) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

std::string_view kind_name(const boost::json::value& v) {
  switch (v.kind()) {
    case boost::json::kind::null:
      return "null";
    case boost::json::kind::bool_:
      return "a boolean";
    case boost::json::kind::int64:
    case boost::json::kind::uint64:
    case boost::json::kind::double_:
      return "a number";
    case boost::json::kind::string:
      return "a string";
    case boost::json::kind::array:
      return "an array";
    case boost::json::kind::object:
      return "an object";
  }
  return "a value";
}

}  // namespace

boost::json::value parse_json_text(std::string_view text) {
  boost::json::stream_parser parser;
  boost::system::error_code ec;
  std::size_t used = parser.write_some(text.data(), text.size(), ec);
  if (!ec) parser.finish(ec);
  // write_some stops after one complete value; anything after it but blanks is an error.
  bool trailing = false;
  if (!ec) {
    while (used < text.size() &&
           (text[used] == ' ' || text[used] == '\n' || text[used] == '\r' || text[used] == '\t')) {
      ++used;
    }
    trailing = used < text.size();
  }
  if (ec || trailing) {
    const std::size_t offset = used;
    const auto [line, column] = position_of(text, offset);
    throw SyntaxError(line, column,
                      "malformed JSON at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " +
                          (trailing ? std::string("unexpected text after the JSON value") : ec.message()));
  }
  return parser.release();
}

FieldReader::FieldReader(const boost::json::value& v, std::string path)
    : object_(v.if_object()), path_(std::move(path)) {
  if (object_ == nullptr) {
    throw FieldError(path_.empty() ? "body" : path_, "must be a JSON object, not " + std::string(kind_name(v)));
  }
}

std::string FieldReader::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool FieldReader::has(std::string_view key) const { return object_->contains(key); }

const boost::json::value& FieldReader::required(std::string_view key) {
  const boost::json::value* v = optional_value(key);
  if (v == nullptr || v->is_null()) throw FieldError(path_of(key), "is required");
  return *v;
}

std::vector<double> FieldReader::number_array(std::string_view key, std::size_t max_size) {
  const auto& v = required(key);
  if (!v.is_array()) throw FieldError(path_of(key), "must be an array of numbers, not " + std::string(kind_name(v)));
  const auto& a = v.get_array();
  if (a.empty()) throw FieldError(path_of(key), "must not be empty");
  if (a.size() > max_size) throw FieldError(path_of(key), "has more than " + std::to_string(max_size) + " values");
  std::vector<double> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& e = a[i];
    const std::string where = path_of(key) + "[" + std::to_string(i) + "]";
    if (!e.is_number()) throw FieldError(where, "must be a number, not " + std::string(kind_name(e)));
    const double d = e.to_number<double>();
    if (!std::isfinite(d)) throw FieldError(where, "must be a finite number");
    out.push_back(d);
  }
  return out;
}

const boost::json::value* FieldReader::optional_value(std::string_view key) {
  if (std::find(seen_.begin(), seen_.end(), key) == seen_.end()) seen_.emplace_back(key);
  return object_->if_contains(key);
}

double FieldReader::number(std::string_view key) {
  const auto& v = required(key);
  if (!v.is_number()) throw FieldError(path_of(key), "must be a number, not " + std::string(kind_name(v)));
  const double d = v.to_number<double>();
  if (!std::isfinite(d)) throw FieldError(path_of(key), "must be a finite number");
  return d;
}

std::optional<double> FieldReader::optional_number(std::string_view key) {
  const auto* v = optional_value(key);
  if (v == nullptr || v->is_null()) return std::nullopt;
  return number(key);
}

std::int64_t FieldReader::integer(std::string_view key) {
  const auto& v = required(key);
  if (v.is_int64()) return v.get_int64();
  if (v.is_uint64() && v.get_uint64() <= static_cast<std::uint64_t>(INT64_MAX)) {
    return static_cast<std::int64_t>(v.get_uint64());
  }
  if (v.is_double() && std::trunc(v.get_double()) == v.get_double() && std::abs(v.get_double()) < 9e15) {
    return static_cast<std::int64_t>(v.get_double());
  }
  throw FieldError(path_of(key), "must be an integer");
}

std::optional<std::int64_t> FieldReader::optional_integer(std::string_view key) {
  const auto* v = optional_value(key);
  if (v == nullptr || v->is_null()) return std::nullopt;
  return integer(key);
}

std::string FieldReader::string(std::string_view key) {
  const auto& v = required(key);
  if (!v.is_string()) throw FieldError(path_of(key), "must be a string, not " + std::string(kind_name(v)));
  std::string s(v.get_string());
  if (s.empty()) throw FieldError(path_of(key), "must not be empty");
  return s;
}

std::optional<std::string> FieldReader::optional_string(std::string_view key) {
  const auto* v = optional_value(key);
  if (v == nullptr || v->is_null()) return std::nullopt;
  return string(key);
}

std::vector<std::string> FieldReader::string_array(std::string_view key) {
  const auto& v = required(key);
  const auto* arr = v.if_array();
  if (arr == nullptr) throw FieldError(path_of(key), "must be an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* s = (*arr)[i].if_string();
    if (s == nullptr) {
      throw FieldError(path_of(key) + "[" + std::to_string(i) + "]", "must be a string");
    }
    out.emplace_back(*s);
  }
  return out;
}

FieldReader FieldReader::object(std::string_view key) { return FieldReader(required(key), path_of(key)); }

void FieldReader::finish() const {
  for (const auto& kv : *object_) {
    if (std::find(seen_.begin(), seen_.end(), kv.key()) == seen_.end()) {
      throw FieldError(path_of(kv.key()), "is not a known field");
    }
  }
}

}  // namespace rotary::json

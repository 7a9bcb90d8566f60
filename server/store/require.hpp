#pragma once
// A record asked for by id that is not there: the one way to say so, whoever looks
// it up (the API answers store::NotFound with 404 and its message).
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "server/store/records.hpp"

namespace rotary::store {

class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<what> <id> does not exist", e.g. "run 12 does not exist".
[[noreturn]] inline void throw_not_found(std::string_view what, Id id) {
  throw NotFound(std::string(what) + " " + std::to_string(id) + " does not exist");
}

// The record found, or NotFound naming it.
template <class T>
T require(std::optional<T> found, std::string_view what, Id id) {
  if (!found) throw_not_found(what, id);
  return std::move(*found);
}

// For a change that reports whether its record was there (an update, a delete).
inline void require(bool found, std::string_view what, Id id) {
  if (!found) throw_not_found(what, id);
}

}  // namespace rotary::store

#pragma once
// A simulation's history as CSV (GET /api/v1/simulations/{id}/history?format=csv),
// read back by the integration tests: the header's columns and the rows' fields (no
// field of a history is quoted).
#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rotary::test {

struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::runtime_error("no column " + name);
    return static_cast<std::size_t>(it - columns.begin());
  }
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t comma; (comma = line.find(',', from)) != std::string::npos; from = comma + 1) {
    out.push_back(line.substr(from, comma - from));
  }
  out.push_back(line.substr(from));
  return out;
}

inline Csv parse_csv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  if (std::getline(in, line)) csv.columns = split_csv_line(line);
  while (std::getline(in, line)) {
    if (!line.empty()) csv.rows.push_back(split_csv_line(line));
  }
  return csv;
}

}  // namespace rotary::test

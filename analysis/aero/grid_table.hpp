#pragma once
// A vector-valued function sampled on a full rectilinear grid and interpolated
// multilinearly between the samples (the paper's "linear interpolation between
// tested points"). Outside the grid each coordinate is held at the nearest edge:
// tables end where the tunnel data end, and extrapolating a stall is worse than
// holding its last value.
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace rotary::analysis {

class GridTable {
 public:
  GridTable() = default;
  // `axes`: strictly increasing sample coordinates per dimension. `values`: row-major
  // with the last axis fastest and the outputs innermost, size Π|axis| · outputs.
  GridTable(std::vector<std::vector<double>> axes, std::size_t outputs, std::vector<double> values);

  [[nodiscard]] std::size_t dimensions() const { return axes_.size(); }
  [[nodiscard]] std::size_t outputs() const { return outputs_; }
  [[nodiscard]] const std::vector<double>& axis(std::size_t d) const { return axes_.at(d); }
  [[nodiscard]] bool contains(std::span<const double> x) const;

  // out[k] for each output k at x (x.size() == dimensions(), out.size() == outputs()).
  void evaluate(std::span<const double> x, std::span<double> out) const;

 private:
  std::vector<std::vector<double>> axes_;
  std::vector<std::size_t> strides_;  // in samples (not values)
  std::size_t outputs_ = 0;
  std::vector<double> values_;
};

// What a CSV table could not be turned into a grid for.
class GridError : public std::runtime_error {
 public:
  explicit GridError(const std::string& message, int line = 0, int column = 0)
      : std::runtime_error(message), line_(line), column_(column) {}
  [[nodiscard]] int line() const { return line_; }      // 1-based, 0 when not about one line
  [[nodiscard]] int column() const { return column_; }  // 1-based, 0 when not about one field

 private:
  int line_;
  int column_;
};

struct NamedGrid {
  GridTable table;
  std::vector<std::string> axis_names;
  std::vector<std::string> output_names;
};

// Reads a CSV whose first `axis_count` columns are grid coordinates and the rest
// outputs; the rows must cover the full grid, each combination once, in any order.
NamedGrid parse_grid_csv(std::string_view csv, std::size_t axis_count, const std::string& what);

}  // namespace rotary::analysis

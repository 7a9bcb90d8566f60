#include "analysis/aero/grid_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "analysis/text/csv_reader.hpp"
#include "analysis/text/number_text.hpp"

namespace rotary::analysis {

GridTable::GridTable(std::vector<std::vector<double>> axes, std::size_t outputs, std::vector<double> values)
    : axes_(std::move(axes)), outputs_(outputs), values_(std::move(values)) {
  if (axes_.empty()) throw GridError("a grid needs at least one axis");
  std::size_t samples = 1;
  strides_.assign(axes_.size(), 1);
  for (std::size_t d = axes_.size(); d-- > 0;) {
    const auto& a = axes_[d];
    if (a.empty()) throw GridError("grid axis " + std::to_string(d) + " has no samples");
    for (std::size_t i = 1; i < a.size(); ++i) {
      if (!(a[i] > a[i - 1])) throw GridError("grid axis " + std::to_string(d) + " is not strictly increasing");
    }
    strides_[d] = samples;
    samples *= a.size();
  }
  if (values_.size() != samples * outputs_) {
    throw GridError("grid of " + std::to_string(samples) + " samples × " + std::to_string(outputs_) +
                    " outputs needs " + std::to_string(samples * outputs_) + " values, got " +
                    std::to_string(values_.size()));
  }
}

bool GridTable::contains(std::span<const double> x) const {
  for (std::size_t d = 0; d < axes_.size(); ++d) {
    if (x[d] < axes_[d].front() || x[d] > axes_[d].back()) return false;
  }
  return true;
}

void GridTable::evaluate(std::span<const double> x, std::span<double> out) const {
  const std::size_t dims = axes_.size();
  // Per axis: the lower sample index and the weight of the upper one.
  std::array<std::size_t, 8> lower{};
  std::array<double, 8> weight{};
  if (dims > lower.size()) throw GridError("grids of more than 8 dimensions are not supported");
  for (std::size_t d = 0; d < dims; ++d) {
    const auto& a = axes_[d];
    if (a.size() == 1 || x[d] <= a.front()) {
      lower[d] = 0;
      weight[d] = 0.0;
      continue;
    }
    if (x[d] >= a.back()) {
      lower[d] = a.size() - 2;
      weight[d] = 1.0;
      continue;
    }
    const auto it = std::upper_bound(a.begin(), a.end(), x[d]);
    const auto hi = static_cast<std::size_t>(it - a.begin());
    lower[d] = hi - 1;
    weight[d] = (x[d] - a[hi - 1]) / (a[hi] - a[hi - 1]);
  }
  // Only the axes where x falls strictly between two samples take part in the
  // blend: an axis on a sample (β = 0, a tested deflection, the edge held) adds a
  // fixed offset instead, so a 4-D table read on two tested values costs 4 corners,
  // not 16.
  std::array<std::size_t, 8> active_stride{};
  std::array<double, 8> active_weight{};
  std::size_t active = 0;
  std::size_t base = 0;
  for (std::size_t d = 0; d < dims; ++d) {
    if (weight[d] == 0.0) {
      base += lower[d] * strides_[d];
    } else if (weight[d] == 1.0) {
      base += (lower[d] + 1) * strides_[d];
    } else {
      base += lower[d] * strides_[d];
      active_stride[active] = strides_[d];
      active_weight[active] = weight[d];
      ++active;
    }
  }
  std::fill(out.begin(), out.end(), 0.0);
  const std::size_t corners = std::size_t{1} << active;
  for (std::size_t c = 0; c < corners; ++c) {
    double w = 1.0;
    std::size_t index = base;
    for (std::size_t a = 0; a < active; ++a) {
      if (((c >> a) & 1U) != 0) {
        w *= active_weight[a];
        index += active_stride[a];
      } else {
        w *= 1.0 - active_weight[a];
      }
    }
    const double* v = &values_[index * outputs_];
    for (std::size_t k = 0; k < outputs_; ++k) out[k] += w * v[k];
  }
}

NamedGrid parse_grid_csv(std::string_view csv, std::size_t axis_count, const std::string& what) {
  CsvReader reader(csv);
  CsvRecord rec;
  if (!reader.next(rec)) throw GridError(what + ": empty table");
  if (rec.fields.size() <= axis_count) {
    throw GridError(what + ": needs " + std::to_string(axis_count) + " axis columns and at least one output");
  }
  NamedGrid g;
  g.axis_names.assign(rec.fields.begin(), rec.fields.begin() + static_cast<std::ptrdiff_t>(axis_count));
  g.output_names.assign(rec.fields.begin() + static_cast<std::ptrdiff_t>(axis_count), rec.fields.end());
  const std::size_t width = rec.fields.size();
  const std::size_t outputs = width - axis_count;
  std::vector<std::vector<double>> rows;
  std::vector<int> lines;
  while (reader.next(rec)) {
    if (rec.fields.size() != width) {
      throw GridError(what + ": line " + std::to_string(rec.line) + " has " + std::to_string(rec.fields.size()) +
                          " fields, the header " + std::to_string(width),
                      rec.line);
    }
    std::vector<double> row(width);
    for (std::size_t i = 0; i < width; ++i) {
      const auto v = parse_double(rec.fields[i]);
      if (!v || !std::isfinite(*v)) {
        throw GridError(what + ": line " + std::to_string(rec.line) + ", column " + std::to_string(i + 1) +
                            " is not a finite number",
                        rec.line, static_cast<int>(i + 1));
      }
      row[i] = *v;
    }
    rows.push_back(std::move(row));
    lines.push_back(rec.line);
  }
  std::vector<std::vector<double>> axes(axis_count);
  for (std::size_t d = 0; d < axis_count; ++d) {
    for (const auto& r : rows) axes[d].push_back(r[d]);
    std::sort(axes[d].begin(), axes[d].end());
    axes[d].erase(std::unique(axes[d].begin(), axes[d].end()), axes[d].end());
  }
  std::size_t samples = 1;
  for (const auto& a : axes) samples *= a.size();
  std::vector<double> values(samples * outputs, 0.0);
  std::vector<int> seen(samples, 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::size_t index = 0;
    for (std::size_t d = 0; d < axis_count; ++d) {
      const auto pos =
          static_cast<std::size_t>(std::lower_bound(axes[d].begin(), axes[d].end(), rows[r][d]) - axes[d].begin());
      index = index * axes[d].size() + pos;
    }
    if (seen[index] != 0) {
      throw GridError(what + ": line " + std::to_string(lines[r]) + " repeats the grid point of line " +
                          std::to_string(seen[index]),
                      lines[r]);
    }
    seen[index] = lines[r];
    std::copy(rows[r].begin() + static_cast<std::ptrdiff_t>(axis_count), rows[r].end(),
              values.begin() + static_cast<std::ptrdiff_t>(index * outputs));
  }
  if (rows.size() != samples) {
    throw GridError(what + ": " + std::to_string(rows.size()) + " rows do not fill the " + std::to_string(samples) +
                    "-point grid of its axes");
  }
  g.table = GridTable(std::move(axes), outputs, std::move(values));
  return g;
}

}  // namespace rotary::analysis

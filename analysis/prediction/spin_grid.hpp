#pragma once
// The tested grid the steady-spin predictor walks (internal to spin_prediction.cpp):
// repeats combined, moments moved to the cg, and everything that does not depend on
// the spin direction (the trigonometry of α and β, the β nearest zero) computed once
// for both directions. Flat arrays indexed by position instead of nested maps: one
// allocation per array, and neighbours in α or β are neighbours in memory.
#include <cstddef>
#include <span>
#include <vector>

#include "analysis/prediction/spin_prediction.hpp"

namespace rotary::analysis::spin {

// One tested condition with what the method uses, moments about the cg.
struct Sample {
  double omega = 0.0;
  double cm = 0.0;
  double cl = 0.0;
  double cn = 0.0;
  double c_lift = 0.0;
  double c_drag = 0.0;
};

Sample lerp(const Sample& a, const Sample& b, double t);

// One (α, β): its samples by Ω̄ ascending are Grid::samples[first, last).
struct Column {
  double beta_deg = 0.0;
  double cos_b = 0.0;
  double sin_b = 0.0;
  std::size_t beta_index = 0;  // into Grid::betas
  std::size_t first = 0;
  std::size_t last = 0;
};

// One tested α: its columns by β ascending are Grid::columns[first, last).
struct Row {
  double alpha_deg = 0.0;
  double sin_a = 0.0;
  double cos_a = 0.0;
  double sin_2a = 0.0;
  std::size_t first = 0;
  std::size_t last = 0;
  std::size_t nearest = 0;  // the column of the β nearest 0 (Fig. 2)
};

struct Grid {
  std::vector<Sample> samples;
  std::vector<Column> columns;
  std::vector<Row> rows;      // by α ascending
  std::vector<double> betas;  // every tested β, ascending, each once
  std::size_t distinct = 0;   // distinct (α, β, Ω̄), = samples.size()

  [[nodiscard]] std::span<const Sample> samples_of(const Column& c) const {
    return std::span<const Sample>(samples).subspan(c.first, c.last - c.first);
  }
  [[nodiscard]] std::span<const Column> columns_of(const Row& r) const {
    return std::span<const Column>(columns).subspan(r.first, r.last - r.first);
  }
};

Grid build_grid(const SpinPredictionInputs& in);

}  // namespace rotary::analysis::spin

#pragma once
// An aerodynamic model built from stored rotary-balance datasets — what a 6-DOF
// flies when the aircraft's data are the tunnel's own rather than GTM's database.
// Each dataset is one control setting's table of total coefficients over (α, β, Ω̄)
// (a rotary balance at Ω̄ = 0 is a static test, so nothing is added for statics);
// between settings the tables are blended with ControlInterpolation's weights; on
// top come increment terms, typically forced-oscillation tables over (α, p̂ | q̂ | r̂).
// Within a table, multilinear in α, β, Ω̄; beyond the tested α, β or Ω̄, held at the
// edge (GridTable's policy): nothing is extrapolated.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/aero/aero_model.hpp"
#include "analysis/aero/buildup_model.hpp"
#include "analysis/aero/control_interpolation.hpp"
#include "analysis/aero/grid_table.hpp"

namespace rotary::analysis {

class DatasetModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct RotaryDataset {
  std::string label;  // how errors name it, e.g. "dataset 7"
  ControlSetting controls;
  std::vector<TestPoint> points;  // body-axis coefficients about the MRC
};

struct DatasetAeroInputs {
  std::vector<RotaryDataset> datasets;
  std::vector<BuildupTerm> increments;  // added to the blended tables
};

// A dataset's points as a grid over (α, β, Ω̄): repeats (α, β to 0.01°, Ω̄ to 1e-4,
// the build-up export's matching) are averaged, and every combination of the tested
// α, β and Ω̄ must be there — a missing one is named in the DatasetModelError.
GridTable rotary_grid_of(const RotaryDataset& d);

class DatasetAeroModel final : public AeroModel {
 public:
  // Throws DatasetModelError: no datasets, an incomplete grid, two datasets at one
  // setting, or settings that vary all three controls independently.
  explicit DatasetAeroModel(DatasetAeroInputs in);
  [[nodiscard]] BodyCoefficients coefficients(const FlowState& s) const override;
  // "rotary datasets": the α, β and Ω̄ every dataset tested (the intersection of
  // their grids: a blend is only as good as its weakest table) and the hull of the
  // tested settings; then each increment term's table.
  [[nodiscard]] std::vector<TableEnvelope> envelope() const override;
  [[nodiscard]] const ControlInterpolation& controls() const { return controls_; }

 private:
  std::vector<GridTable> grids_;
  ControlInterpolation controls_;
  BuildupModel increments_;
};

}  // namespace rotary::analysis

#pragma once
// From a point's stream to stored rows: reduce it with the run's context (model,
// calibration, zero, tares) and store the run point, its raw blocks and, for a
// wind-on point, the test point of the run's dataset, all in the caller's
// transaction. Also the re-reduction of a whole run from the raw blocks it kept.
#include <optional>
#include <vector>

#include "acquisition/reduction.hpp"
#include "acquisition/run_spec.hpp"
#include "server/store/run_repository.hpp"

namespace rotary::runs {

struct RunContext {
  store::RunRecord run;
  acquisition::RunSpec spec;
  acquisition::ModelGeometry model;
  acquisition::BalanceCalibration calibration;
  double saturation_mv_v = 0.0;
  acquisition::RunZeros zeros;                 // the opening zero once stored, the closing one at the end
  std::vector<acquisition::TareRecord> tares;  // of the configuration, for wind-on runs
  acquisition::ReductionLimits limits;
};

// Reads everything the reduction of the run's points needs; creates the rig's row
// (with the simulated balance's calibration) on its first run.
RunContext load_run_context(store::Connection& c, store::Id run_id);

struct CompletedPoint {
  acquisition::PointBegin begin;
  std::vector<acquisition::SampleBlock> blocks;  // in block order
  std::vector<acquisition::Tunnel> tunnel;
};

struct StoredOutcome {
  store::RunPointRecord run_point;
  std::optional<analysis::TestPoint> point;      // wind-on points
  std::optional<acquisition::ZeroReading> zero;  // a zero point's bridges and time
};

StoredOutcome reduce_and_store(store::Connection& c, const RunContext& ctx, const CompletedPoint& p, bool keep_raw);

struct RereductionSummary {
  std::int64_t reduced = 0;
  std::int64_t without_raw = 0;  // kept as they were: their raw blocks are gone
  std::int64_t flagged = 0;
};
// Reduces every point of the run again from its raw blocks with the rig's current
// calibration, the configuration's current tares and both of the run's zeros;
// updates the stored points.
RereductionSummary rereduce_run(store::Connection& c, store::Id run_id);

}  // namespace rotary::runs

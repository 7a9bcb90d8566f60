#pragma once
// Whether a rig may stream the point it begins: the run must be the rig's, the point
// one the run has, at the set-point and controls the run asked for, and the next one
// to store (an earlier one is acknowledged again, not stored twice). Pure: the run,
// its spec and its progress in; the answer out.
#include <cstdint>
#include <string>

#include "acquisition/protocol.hpp"
#include "acquisition/run_spec.hpp"
#include "server/runs/ingest_session.hpp"
#include "server/store/run_repository.hpp"

namespace rotary::runs {

// The hello a run's rig gives: rotaryd's own rig marks itself, so that a TCP rig
// cannot stream into a simulated run by naming the same rig.
std::string expected_rig_id(const store::RunRecord& run);

// For a run being streamed, `points_done` of it stored. An already_stored answer
// carries no test point id: the caller looks it up.
PointSink::Admission check_point_begin(const store::RunRecord& run, const acquisition::RunSpec& spec,
                                       std::int64_t points_done, const std::string& rig_id,
                                       const acquisition::PointBegin& begin);

// For a run nobody is streaming now (finished, queued, or gone while the rig was
// away): only a point it already has is acknowledged again.
PointSink::Admission check_point_begin_idle(const store::RunRecord& run, const std::string& rig_id,
                                            const acquisition::PointBegin& begin);

}  // namespace rotary::runs

#pragma once
// The JSON shapes of runs and their points, shared by the API and the events, and
// the events a run announces.
#include <boost/json/object.hpp>

#include "acquisition/balance.hpp"
#include "analysis/aircraft/aircraft.hpp"
#include "server/runs/reduction_stage.hpp"
#include "server/store/run_repository.hpp"

namespace rotary::runs {

// CX…Cn, CL, CD and "uncertainty" (null when not measured), added to `o`.
void add_coefficients(boost::json::object& o, const analysis::TestPoint& p);
boost::json::object to_json(const store::RunRecord& r);
boost::json::object to_json(const store::RunPointRecord& p);
boost::json::array flag_list(std::uint32_t flags);
boost::json::array six(const store::Six& v);

// A "point" event: the stored run point as the API shows it (less stored_at, which
// the database stamps), its run's dataset and progress, and the coefficients of a
// wind-on point.
boost::json::object point_event(const StoredOutcome& out, const store::RunRecord& run);
// A "reduced" event: a run reduced again from its raw blocks.
boost::json::object reduced_event(store::Id run_id, std::optional<store::Id> dataset_id,
                                  const RereductionSummary& summary);

// Model-scale geometry of a configuration: the stored one, else the default for its aircraft.
acquisition::ModelGeometry model_geometry_of(const std::optional<std::string>& model_json,
                                             const analysis::ReferenceGeometry& aircraft);

}  // namespace rotary::runs

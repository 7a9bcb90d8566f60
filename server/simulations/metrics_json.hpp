#pragma once
// Spin metrics as JSON (kept with a simulation, and answered by the API).
#include <boost/json/object.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/simulation/sixdof.hpp"
#include "analysis/simulation/spin_metrics.hpp"
#include "analysis/trainer/trainer_flight.hpp"

namespace rotary::simulations {

boost::json::object to_json(const analysis::SpinMetrics& m);

// What the integration adds to the metrics: "steps", "diverged_at_s", "stopped"
// (duration, diverged, outside_data, ground or cancelled), "stopped_outside"
// ({table, variable, value} for a stop at the data's edge, else null) and
// "envelope": {tables, outside_s, first_exit_s, excursions: [{table, variable,
// range: [lo, hi], first_exit_s, outside_s, worst}]}.
void add_integration(boost::json::object& metrics, const analysis::TimeHistory& h);

// What a trainer flight adds (issue 16): "trainer": {trainer_id, seed, mode, side,
// departure_at_s, recovery_at_s, frames, uncovered_controls, events: [{t_s, kind,
// detail}]}, and "stopped" and "envelope" as a 6-DOF's (a trainer has no tables to
// leave: outside_s 0). `stopped`: why the flight ended ("ground" or "duration" for
// a scripted flight; a session's end reason); none: from the flight's last row.
void add_trainer_flight(boost::json::object& metrics, const analysis::TrainerFlight& f, long long trainer_id,
                        std::uint64_t seed, std::optional<std::string_view> stopped = std::nullopt);
// The recovery input of a stored simulation's metrics (a trainer flight's), if any.
std::optional<double> trainer_recovery_at(const boost::json::value& metrics);

// The envelope's table names in the order of a history row's outside_tables bits;
// empty for metrics stored before they were tracked.
std::vector<std::string> envelope_tables(const boost::json::value& metrics);

}  // namespace rotary::simulations

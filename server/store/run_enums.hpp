#pragma once
// The states and kinds of runs and simulations, with their one text form: the names
// the schema's CHECK constraints admit, which the API and the events show as they
// are. Compare the enums, never the text.
#include <optional>
#include <string_view>

namespace rotary::store {

enum class RunState { queued, running, completed, aborted, interrupted, failed };
enum class RunKind { wind_on, tare };
enum class RunSource { simulated, external };  // rotaryd's own rig, or a rig over TCP
enum class RunPointKind { zero, wind_on, tare };
enum class SimulationState { queued, running, completed, failed, cancelled };

std::string_view name(RunState s);
std::string_view name(RunKind k);
std::string_view name(RunSource s);
std::string_view name(RunPointKind k);
std::string_view name(SimulationState s);

std::optional<RunState> run_state_from_name(std::string_view text);
std::optional<RunKind> run_kind_from_name(std::string_view text);
std::optional<RunSource> run_source_from_name(std::string_view text);
std::optional<RunPointKind> run_point_kind_from_name(std::string_view text);
std::optional<SimulationState> simulation_state_from_name(std::string_view text);

// Queued or running: its rig owns it.
constexpr bool active(RunState s) { return s == RunState::queued || s == RunState::running; }
// Stopped before its last point and able to carry on from there.
constexpr bool resumable(RunState s) {
  return s == RunState::aborted || s == RunState::interrupted || s == RunState::failed;
}
// Runs whose raw blocks retention may drop.
constexpr bool finished_for_good(RunState s) {
  return s == RunState::completed || s == RunState::aborted || s == RunState::failed;
}

}  // namespace rotary::store

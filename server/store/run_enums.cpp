#include "server/store/run_enums.hpp"

#include "analysis/text/enum_names.hpp"

namespace rotary::store {
namespace {

using analysis::EnumNames;

constexpr EnumNames<RunState, 6> run_states{{{{RunState::queued, "queued"},
                                              {RunState::running, "running"},
                                              {RunState::completed, "completed"},
                                              {RunState::aborted, "aborted"},
                                              {RunState::interrupted, "interrupted"},
                                              {RunState::failed, "failed"}}}};
constexpr EnumNames<RunKind, 2> run_kinds{{{{RunKind::wind_on, "wind_on"}, {RunKind::tare, "tare"}}}};
constexpr EnumNames<RunSource, 2> run_sources{
    {{{RunSource::simulated, "simulated"}, {RunSource::external, "external"}}}};
constexpr EnumNames<RunPointKind, 3> run_point_kinds{
    {{{RunPointKind::zero, "zero"}, {RunPointKind::wind_on, "wind_on"}, {RunPointKind::tare, "tare"}}}};
constexpr EnumNames<SimulationState, 5> simulation_states{{{{SimulationState::queued, "queued"},
                                                            {SimulationState::running, "running"},
                                                            {SimulationState::completed, "completed"},
                                                            {SimulationState::failed, "failed"},
                                                            {SimulationState::cancelled, "cancelled"}}}};

}  // namespace

std::string_view name(RunState s) { return run_states.name(s); }
std::string_view name(RunKind k) { return run_kinds.name(k); }
std::string_view name(RunSource s) { return run_sources.name(s); }
std::string_view name(RunPointKind k) { return run_point_kinds.name(k); }
std::string_view name(SimulationState s) { return simulation_states.name(s); }

std::optional<RunState> run_state_from_name(std::string_view t) { return run_states.value(t); }
std::optional<RunKind> run_kind_from_name(std::string_view t) { return run_kinds.value(t); }
std::optional<RunSource> run_source_from_name(std::string_view t) { return run_sources.value(t); }
std::optional<RunPointKind> run_point_kind_from_name(std::string_view t) { return run_point_kinds.value(t); }
std::optional<SimulationState> simulation_state_from_name(std::string_view t) { return simulation_states.value(t); }

}  // namespace rotary::store

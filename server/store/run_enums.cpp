#include "server/store/run_enums.hpp"

#include <array>
#include <utility>

namespace rotary::store {
namespace {

template <class E, std::size_t N>
using Names = std::array<std::pair<E, std::string_view>, N>;

constexpr Names<RunState, 6> run_states{{{RunState::queued, "queued"},
                                         {RunState::running, "running"},
                                         {RunState::completed, "completed"},
                                         {RunState::aborted, "aborted"},
                                         {RunState::interrupted, "interrupted"},
                                         {RunState::failed, "failed"}}};
constexpr Names<RunKind, 2> run_kinds{{{RunKind::wind_on, "wind_on"}, {RunKind::tare, "tare"}}};
constexpr Names<RunSource, 2> run_sources{{{RunSource::simulated, "simulated"}, {RunSource::external, "external"}}};
constexpr Names<RunPointKind, 3> run_point_kinds{
    {{RunPointKind::zero, "zero"}, {RunPointKind::wind_on, "wind_on"}, {RunPointKind::tare, "tare"}}};
constexpr Names<SimulationState, 4> simulation_states{{{SimulationState::queued, "queued"},
                                                       {SimulationState::running, "running"},
                                                       {SimulationState::completed, "completed"},
                                                       {SimulationState::failed, "failed"}}};

template <class E, std::size_t N>
std::string_view name_in(const Names<E, N>& names, E e) {
  for (const auto& [value, text] : names) {
    if (value == e) return text;
  }
  return "?";  // not reached: every enumerator is in its table
}

template <class E, std::size_t N>
std::optional<E> value_in(const Names<E, N>& names, std::string_view text) {
  for (const auto& [value, t] : names) {
    if (t == text) return value;
  }
  return std::nullopt;
}

}  // namespace

std::string_view name(RunState s) { return name_in(run_states, s); }
std::string_view name(RunKind k) { return name_in(run_kinds, k); }
std::string_view name(RunSource s) { return name_in(run_sources, s); }
std::string_view name(RunPointKind k) { return name_in(run_point_kinds, k); }
std::string_view name(SimulationState s) { return name_in(simulation_states, s); }

std::optional<RunState> run_state_from_name(std::string_view t) { return value_in(run_states, t); }
std::optional<RunKind> run_kind_from_name(std::string_view t) { return value_in(run_kinds, t); }
std::optional<RunSource> run_source_from_name(std::string_view t) { return value_in(run_sources, t); }
std::optional<RunPointKind> run_point_kind_from_name(std::string_view t) { return value_in(run_point_kinds, t); }
std::optional<SimulationState> simulation_state_from_name(std::string_view t) { return value_in(simulation_states, t); }

}  // namespace rotary::store

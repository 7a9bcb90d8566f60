#pragma once
// 6-DOF simulations: the request as sent, state, metrics and the time history.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/run_enums.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

struct SimulationRecord {
  Id id = 0;
  std::optional<Id> aircraft_id;  // none: a flight of a trainer that has no aircraft
  std::optional<Id> trainer_id;   // a trainer flight (issue 16)
  SimulationState state = SimulationState::queued;
  std::string request_json;
  std::optional<std::string> metrics_json;
  std::optional<std::string> error;
  std::int64_t history_rows = 0;
  std::optional<Id> token_id;
  std::string created_at;
  std::optional<std::string> started_at;
  std::optional<std::string> finished_at;
};

Id insert_simulation(Connection& c, std::optional<Id> aircraft_id, const std::string& request_json,
                     std::optional<Id> token_id, std::optional<Id> trainer_id = std::nullopt);
std::optional<SimulationRecord> find_simulation(Connection& c, Id id);
// Newest first.
std::vector<SimulationRecord> list_simulations(Connection& c, std::int64_t limit);
std::vector<SimulationRecord> simulations_in_state(Connection& c, SimulationState state);
void mark_simulation_running(Connection& c, Id id);
// `state`: completed, or cancelled for a run stopped by a cancel (its history up to there).
void finish_simulation(Connection& c, Id id, SimulationState state, const std::string& metrics_json, std::int64_t rows,
                       std::span<const std::uint8_t> history);
// A queued simulation cancelled before it ran: no metrics, no history.
void cancel_queued_simulation(Connection& c, Id id);
// A running simulation interrupted by shutdown: queued again, to run from its start.
void requeue_simulation(Connection& c, Id id);
void fail_simulation(Connection& c, Id id, const std::string& error);
// The packed history; empty when there is none.
std::vector<std::uint8_t> simulation_history(Connection& c, Id id);

}  // namespace rotary::store

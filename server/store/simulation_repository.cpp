#include "server/store/simulation_repository.hpp"

#include <stdexcept>

namespace rotary::store {
namespace {

constexpr const char* select_simulation =
    "SELECT id, aircraft_id, trainer_id, state, request_json, metrics_json, error, history_rows, token_id, created_at, "
    "started_at, finished_at FROM simulation ";

SimulationState state_of(const std::string& text) {
  const auto s = simulation_state_from_name(text);
  if (!s) throw std::runtime_error("a stored simulation has the unknown state '" + text + "'");
  return *s;
}

SimulationRecord read_simulation(const Statement& st) {
  Row row(st);
  SimulationRecord r;
  r.id = row.integer();
  r.aircraft_id = row.optional_integer();
  r.trainer_id = row.optional_integer();
  r.state = state_of(row.text());
  r.request_json = row.text();
  r.metrics_json = row.optional_text();
  r.error = row.optional_text();
  r.history_rows = row.integer();
  r.token_id = row.optional_integer();
  r.created_at = row.text();
  r.started_at = row.optional_text();
  r.finished_at = row.optional_text();
  return r;
}

}  // namespace

Id insert_simulation(Connection& c, std::optional<Id> aircraft_id, const std::string& request_json,
                     std::optional<Id> token_id, std::optional<Id> trainer_id) {
  c.cached(
       "INSERT INTO simulation(aircraft_id, trainer_id, state, request_json, token_id) VALUES (?, ?, 'queued', ?, ?)")
      .bind_all(aircraft_id, trainer_id, request_json, token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<SimulationRecord> find_simulation(Connection& c, Id id) {
  return first_row(c.cached(std::string(select_simulation) + "WHERE id = ?").bind_all(id), read_simulation);
}

std::vector<SimulationRecord> list_simulations(Connection& c, std::int64_t limit) {
  return all_rows(c.cached(std::string(select_simulation) + "ORDER BY id DESC LIMIT ?").bind_all(limit),
                  read_simulation);
}

std::vector<SimulationRecord> simulations_in_state(Connection& c, SimulationState state) {
  return all_rows(c.cached(std::string(select_simulation) + "WHERE state = ? ORDER BY id").bind_all(name(state)),
                  read_simulation);
}

void mark_simulation_running(Connection& c, Id id) {
  c.cached("UPDATE simulation SET state = 'running', started_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?")
      .bind_all(id)
      .run();
}

void finish_simulation(Connection& c, Id id, SimulationState state, const std::string& metrics_json, std::int64_t rows,
                       std::span<const std::uint8_t> history) {
  c.cached(
       "UPDATE simulation SET state = ?, metrics_json = ?, history_rows = ?, history = ?, error = NULL, "
       "finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?")
      .bind(1, name(state))
      .bind(2, metrics_json)
      .bind(3, rows)
      .bind_blob(4, history.data(), history.size())
      .bind(5, id)
      .run();
}

void cancel_queued_simulation(Connection& c, Id id) {
  c.cached(
       "UPDATE simulation SET state = 'cancelled', finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
       "WHERE id = ? AND state = 'queued'")
      .bind_all(id)
      .run();
}

void requeue_simulation(Connection& c, Id id) {
  c.cached("UPDATE simulation SET state = 'queued', started_at = NULL WHERE id = ? AND state = 'running'")
      .bind_all(id)
      .run();
}

void fail_simulation(Connection& c, Id id, const std::string& error) {
  c.cached(
       "UPDATE simulation SET state = 'failed', error = ?, finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
       "WHERE id = ?")
      .bind_all(error, id)
      .run();
}

std::vector<std::uint8_t> simulation_history(Connection& c, Id id) {
  auto& st = c.cached("SELECT history FROM simulation WHERE id = ?").bind_all(id);
  if (!st.step() || st.is_null(0)) return {};
  const auto b = st.get_blob(0);
  return {b.begin(), b.end()};
}

}  // namespace rotary::store

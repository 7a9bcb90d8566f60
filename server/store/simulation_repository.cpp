#include "server/store/simulation_repository.hpp"

namespace rotary::store {
namespace {

constexpr const char* select_simulation =
    "SELECT id, aircraft_id, state, request_json, metrics_json, error, history_rows, token_id, created_at, "
    "started_at, finished_at FROM simulation ";

SimulationRecord read_simulation(const Statement& st) {
  SimulationRecord r;
  r.id = st.get_int64(0);
  r.aircraft_id = st.get_int64(1);
  r.state = st.get_text(2);
  r.request_json = st.get_text(3);
  r.metrics_json = st.get_optional_text(4);
  r.error = st.get_optional_text(5);
  r.history_rows = st.get_int64(6);
  r.token_id = st.get_optional_int64(7);
  r.created_at = st.get_text(8);
  r.started_at = st.get_optional_text(9);
  r.finished_at = st.get_optional_text(10);
  return r;
}

}  // namespace

Id insert_simulation(Connection& c, Id aircraft_id, const std::string& request_json, std::optional<Id> token_id) {
  auto& st = c.cached("INSERT INTO simulation(aircraft_id, state, request_json, token_id) VALUES (?, 'queued', ?, ?)");
  st.bind(1, aircraft_id).bind(2, request_json).bind(3, token_id).run();
  return c.last_insert_rowid();
}

std::optional<SimulationRecord> find_simulation(Connection& c, Id id) {
  auto& st = c.cached(std::string(select_simulation) + "WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_simulation(st);
}

std::vector<SimulationRecord> list_simulations(Connection& c, std::int64_t limit) {
  auto& st = c.cached(std::string(select_simulation) + "ORDER BY id DESC LIMIT ?");
  st.bind(1, limit);
  std::vector<SimulationRecord> out;
  while (st.step()) out.push_back(read_simulation(st));
  return out;
}

std::vector<SimulationRecord> simulations_in_state(Connection& c, const std::string& state) {
  auto& st = c.cached(std::string(select_simulation) + "WHERE state = ? ORDER BY id");
  st.bind(1, state);
  std::vector<SimulationRecord> out;
  while (st.step()) out.push_back(read_simulation(st));
  return out;
}

void mark_simulation_running(Connection& c, Id id) {
  auto& st = c.cached(
      "UPDATE simulation SET state = 'running', started_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?");
  st.bind(1, id).run();
}

void finish_simulation(Connection& c, Id id, const std::string& metrics_json, std::int64_t rows,
                       std::span<const std::uint8_t> history) {
  auto& st = c.cached(
      "UPDATE simulation SET state = 'completed', metrics_json = ?, history_rows = ?, history = ?, error = NULL, "
      "finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?");
  st.bind(1, metrics_json).bind(2, rows).bind_blob(3, history.data(), history.size()).bind(4, id).run();
}

void fail_simulation(Connection& c, Id id, const std::string& error) {
  auto& st = c.cached(
      "UPDATE simulation SET state = 'failed', error = ?, finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
      "WHERE id = ?");
  st.bind(1, error).bind(2, id).run();
}

std::vector<std::uint8_t> simulation_history(Connection& c, Id id) {
  auto& st = c.cached("SELECT history FROM simulation WHERE id = ?");
  st.bind(1, id);
  if (!st.step() || st.is_null(0)) return {};
  const auto b = st.get_blob(0);
  return {b.begin(), b.end()};
}

}  // namespace rotary::store

#include "server/store/trainer_repository.hpp"

#include <stdexcept>

#include "analysis/text/enum_names.hpp"

namespace rotary::store {
namespace {

constexpr analysis::EnumNames<TrainerJobState, 4> job_states{{{{TrainerJobState::queued, "queued"},
                                                               {TrainerJobState::running, "running"},
                                                               {TrainerJobState::completed, "completed"},
                                                               {TrainerJobState::failed, "failed"}}}};

constexpr const char* select_trainer =
    "SELECT id, name, aircraft_id, parameters_json, provenance_json, card_json, token_id, created_at FROM trainer ";

TrainerRecord read_trainer(const Statement& st) {
  Row row(st);
  TrainerRecord r;
  r.id = row.integer();
  r.name = row.text();
  r.aircraft_id = row.optional_integer();
  r.parameters_json = row.text();
  r.provenance_json = row.optional_text();
  r.card_json = row.optional_text();
  r.token_id = row.optional_integer();
  r.created_at = row.text();
  return r;
}

constexpr const char* select_job =
    "SELECT id, aircraft_id, state, request_json, simulations_json, trainer_id, error, token_id, created_at, "
    "finished_at FROM trainer_job ";

TrainerJobRecord read_job(const Statement& st) {
  Row row(st);
  TrainerJobRecord r;
  r.id = row.integer();
  r.aircraft_id = row.integer();
  const std::string state = row.text();
  const auto s = job_states.value(state);
  if (!s) throw std::runtime_error("a stored trainer job has the unknown state '" + state + "'");
  r.state = *s;
  r.request_json = row.text();
  r.simulations_json = row.optional_text();
  r.trainer_id = row.optional_integer();
  r.error = row.optional_text();
  r.token_id = row.optional_integer();
  r.created_at = row.text();
  r.finished_at = row.optional_text();
  return r;
}

}  // namespace

std::string_view name(TrainerJobState s) { return job_states.name(s); }

Id insert_trainer(Connection& c, const NewTrainer& t) {
  c.cached(
       "INSERT INTO trainer(name, aircraft_id, parameters_json, provenance_json, card_json, token_id) "
       "VALUES (?, ?, ?, ?, ?, ?)")
      .bind_all(t.name, t.aircraft_id, t.parameters_json, t.provenance_json, t.card_json, t.token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<TrainerRecord> find_trainer(Connection& c, Id id) {
  return first_row(c.cached(std::string(select_trainer) + "WHERE id = ?").bind_all(id), read_trainer);
}

std::vector<TrainerRecord> list_trainers(Connection& c) {
  return all_rows(c.cached(std::string(select_trainer) + "ORDER BY id"), read_trainer);
}

Id insert_trainer_job(Connection& c, Id aircraft_id, const std::string& request_json, std::optional<Id> token_id) {
  c.cached("INSERT INTO trainer_job(aircraft_id, state, request_json, token_id) VALUES (?, 'queued', ?, ?)")
      .bind_all(aircraft_id, request_json, token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<TrainerJobRecord> find_trainer_job(Connection& c, Id id) {
  return first_row(c.cached(std::string(select_job) + "WHERE id = ?").bind_all(id), read_job);
}

std::vector<TrainerJobRecord> trainer_jobs_in_state(Connection& c, TrainerJobState state) {
  return all_rows(c.cached(std::string(select_job) + "WHERE state = ? ORDER BY id").bind_all(name(state)), read_job);
}

void set_trainer_job_running(Connection& c, Id id, const std::string& simulations_json) {
  c.cached("UPDATE trainer_job SET state = 'running', simulations_json = ? WHERE id = ?")
      .bind_all(simulations_json, id)
      .run();
}

void complete_trainer_job(Connection& c, Id id, Id trainer_id) {
  c.cached(
       "UPDATE trainer_job SET state = 'completed', trainer_id = ?, "
       "finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?")
      .bind_all(trainer_id, id)
      .run();
}

void fail_trainer_job(Connection& c, Id id, const std::string& error) {
  c.cached(
       "UPDATE trainer_job SET state = 'failed', error = ?, finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
       "WHERE id = ?")
      .bind_all(error, id)
      .run();
}

}  // namespace rotary::store

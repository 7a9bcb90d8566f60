#pragma once
// Spin trainers (issue 16): parameter sets as JSON, with the aircraft whose 6-DOF
// flies their normal flight, a generated trainer's provenance and card; and trainer
// jobs, the generations of a trainer from an aircraft's data.
#include <optional>
#include <string>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

struct TrainerRecord {
  Id id = 0;
  std::string name;
  std::optional<Id> aircraft_id;
  std::string parameters_json;
  std::optional<std::string> provenance_json;
  std::optional<std::string> card_json;
  std::optional<Id> token_id;
  std::string created_at;
};

struct NewTrainer {
  std::string name;
  std::optional<Id> aircraft_id;
  std::string parameters_json;
  std::optional<std::string> provenance_json;
  std::optional<std::string> card_json;
  std::optional<Id> token_id;
};

Id insert_trainer(Connection& c, const NewTrainer& t);
std::optional<TrainerRecord> find_trainer(Connection& c, Id id);
std::vector<TrainerRecord> list_trainers(Connection& c);  // by id

enum class TrainerJobState { queued, running, completed, failed };
std::string_view name(TrainerJobState s);

struct TrainerJobRecord {
  Id id = 0;
  Id aircraft_id = 0;
  TrainerJobState state = TrainerJobState::queued;
  std::string request_json;
  std::optional<std::string> simulations_json;  // {"role": simulation id, …}
  std::optional<Id> trainer_id;
  std::optional<std::string> error;
  std::optional<Id> token_id;
  std::string created_at;
  std::optional<std::string> finished_at;
};

Id insert_trainer_job(Connection& c, Id aircraft_id, const std::string& request_json, std::optional<Id> token_id);
std::optional<TrainerJobRecord> find_trainer_job(Connection& c, Id id);
std::vector<TrainerJobRecord> trainer_jobs_in_state(Connection& c, TrainerJobState state);
void set_trainer_job_running(Connection& c, Id id, const std::string& simulations_json);
void complete_trainer_job(Connection& c, Id id, Id trainer_id);
void fail_trainer_job(Connection& c, Id id, const std::string& error);

}  // namespace rotary::store

#pragma once
// Flying the trainer (issue 17): acceptance cards kept with their trainer, and the
// real-time sessions flown on it (who, how set up, how ended, the simulation kept).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

struct TrainerCardRecord {
  Id id = 0;
  Id trainer_id = 0;
  std::string name;
  std::string card_json;
  std::optional<Id> token_id;
  std::string created_at;
};

Id insert_trainer_card(Connection& c, Id trainer_id, const std::string& name, const std::string& card_json,
                       std::optional<Id> token_id);
std::optional<TrainerCardRecord> find_trainer_card(Connection& c, Id id);
std::vector<TrainerCardRecord> trainer_cards(Connection& c, Id trainer_id);  // by id

enum class TrainerSessionState { waiting, flying, ended };
std::string_view name(TrainerSessionState s);

struct TrainerSessionRecord {
  Id id = 0;
  Id trainer_id = 0;
  TrainerSessionState state = TrainerSessionState::waiting;
  std::string setup_json;
  std::optional<Id> token_id;
  std::optional<std::string> end_reason;
  std::optional<Id> simulation_id;
  std::optional<std::string> verdict_json;
  std::string created_at;
  std::optional<std::string> ended_at;
};

Id insert_trainer_session(Connection& c, Id trainer_id, const std::string& setup_json, std::optional<Id> token_id);
std::optional<TrainerSessionRecord> find_trainer_session(Connection& c, Id id);
// Newest first.
std::vector<TrainerSessionRecord> recent_trainer_sessions(Connection& c, std::int64_t limit);
void set_trainer_session_flying(Connection& c, Id id);
void end_trainer_session(Connection& c, Id id, std::string_view reason, std::optional<Id> simulation_id,
                         const std::optional<std::string>& verdict_json);
// At start: sessions left waiting or flying by a daemon that stopped are ended as
// `reason`; how many.
std::int64_t end_stale_trainer_sessions(Connection& c, std::string_view reason);

}  // namespace rotary::store

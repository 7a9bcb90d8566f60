#include "server/store/trainer_session_repository.hpp"

#include <stdexcept>

#include "analysis/text/enum_names.hpp"

namespace rotary::store {
namespace {

constexpr analysis::EnumNames<TrainerSessionState, 3> session_states{{{{TrainerSessionState::waiting, "waiting"},
                                                                       {TrainerSessionState::flying, "flying"},
                                                                       {TrainerSessionState::ended, "ended"}}}};

constexpr const char* select_card = "SELECT id, trainer_id, name, card_json, token_id, created_at FROM trainer_card ";

TrainerCardRecord read_card(const Statement& st) {
  Row row(st);
  TrainerCardRecord r;
  r.id = row.integer();
  r.trainer_id = row.integer();
  r.name = row.text();
  r.card_json = row.text();
  r.token_id = row.optional_integer();
  r.created_at = row.text();
  return r;
}

constexpr const char* select_session =
    "SELECT id, trainer_id, state, setup_json, token_id, end_reason, simulation_id, verdict_json, created_at, "
    "ended_at FROM trainer_session ";

TrainerSessionRecord read_session(const Statement& st) {
  Row row(st);
  TrainerSessionRecord r;
  r.id = row.integer();
  r.trainer_id = row.integer();
  const std::string state = row.text();
  const auto s = session_states.value(state);
  if (!s) throw std::runtime_error("a stored trainer session has the unknown state '" + state + "'");
  r.state = *s;
  r.setup_json = row.text();
  r.token_id = row.optional_integer();
  r.end_reason = row.optional_text();
  r.simulation_id = row.optional_integer();
  r.verdict_json = row.optional_text();
  r.created_at = row.text();
  r.ended_at = row.optional_text();
  return r;
}

}  // namespace

std::string_view name(TrainerSessionState s) { return session_states.name(s); }

Id insert_trainer_card(Connection& c, Id trainer_id, const std::string& name, const std::string& card_json,
                       std::optional<Id> token_id) {
  c.cached("INSERT INTO trainer_card(trainer_id, name, card_json, token_id) VALUES (?, ?, ?, ?)")
      .bind_all(trainer_id, name, card_json, token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<TrainerCardRecord> find_trainer_card(Connection& c, Id id) {
  return first_row(c.cached(std::string(select_card) + "WHERE id = ?").bind_all(id), read_card);
}

std::vector<TrainerCardRecord> trainer_cards(Connection& c, Id trainer_id) {
  return all_rows(c.cached(std::string(select_card) + "WHERE trainer_id = ? ORDER BY id").bind_all(trainer_id),
                  read_card);
}

Id insert_trainer_session(Connection& c, Id trainer_id, const std::string& setup_json, std::optional<Id> token_id) {
  c.cached("INSERT INTO trainer_session(trainer_id, state, setup_json, token_id) VALUES (?, 'waiting', ?, ?)")
      .bind_all(trainer_id, setup_json, token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<TrainerSessionRecord> find_trainer_session(Connection& c, Id id) {
  return first_row(c.cached(std::string(select_session) + "WHERE id = ?").bind_all(id), read_session);
}

std::vector<TrainerSessionRecord> recent_trainer_sessions(Connection& c, std::int64_t limit) {
  return all_rows(c.cached(std::string(select_session) + "ORDER BY id DESC LIMIT ?").bind_all(limit), read_session);
}

void set_trainer_session_flying(Connection& c, Id id) {
  c.cached("UPDATE trainer_session SET state = 'flying' WHERE id = ? AND state = 'waiting'").bind_all(id).run();
}

void end_trainer_session(Connection& c, Id id, std::string_view reason, std::optional<Id> simulation_id,
                         const std::optional<std::string>& verdict_json) {
  c.cached(
       "UPDATE trainer_session SET state = 'ended', end_reason = ?, simulation_id = ?, verdict_json = ?, "
       "ended_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ? AND state <> 'ended'")
      .bind_all(std::string(reason), simulation_id, verdict_json, id)
      .run();
}

std::int64_t end_stale_trainer_sessions(Connection& c, std::string_view reason) {
  c.cached(
       "UPDATE trainer_session SET state = 'ended', end_reason = ?, "
       "ended_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE state <> 'ended'")
      .bind_all(std::string(reason))
      .run();
  return c.changes();
}

}  // namespace rotary::store

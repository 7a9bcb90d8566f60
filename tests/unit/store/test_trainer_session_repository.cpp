// Flying the trainer's storage (issue 17, schema 0012): cards kept with their trainer,
// and sessions inserted waiting, set flying, ended once (with their simulation and
// verdict), listed newest first, and those a stopped daemon left live ended at start.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "server/store/simulation_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/trainer_repository.hpp"
#include "server/store/trainer_session_repository.hpp"

namespace rotary::trainer_session_store_tests {

using namespace rotary::store;

class TrainerSessionStore : public ::testing::Test {
 protected:
  void SetUp() override {
    trainer_ = store_.write([](Connection& c) {
      return insert_trainer(c,
                            {"TA-4J", std::nullopt, R"({"name":"TA-4J"})", std::nullopt, std::nullopt, std::nullopt});
    });
    other_ = store_.write([](Connection& c) {
      return insert_trainer(c,
                            {"other", std::nullopt, R"({"name":"other"})", std::nullopt, std::nullopt, std::nullopt});
    });
  }
  template <class F>
  auto read(F f) {
    return store_.read(f);
  }
  template <class F>
  auto write(F f) {
    return store_.write(f);
  }

  Store store_{{":memory:"}};
  Id trainer_ = 0;
  Id other_ = 0;
};

TEST_F(TrainerSessionStore, CardsAreKeptWithTheirTrainerInOrder) {
  const Id a = write([&](Connection& c) { return insert_trainer_card(c, trainer_, "Table A2", R"({"items":[]})", 5); });
  const Id b =
      write([&](Connection& c) { return insert_trainer_card(c, trainer_, "Table A3", R"({"x":1})", std::nullopt); });
  const Id elsewhere =
      write([&](Connection& c) { return insert_trainer_card(c, other_, "Other", "{}", std::nullopt); });
  EXPECT_LT(a, b);

  const auto found = read([&](Connection& c) { return find_trainer_card(c, a); });
  ASSERT_TRUE(found);
  EXPECT_EQ(found->id, a);
  EXPECT_EQ(found->trainer_id, trainer_);
  EXPECT_EQ(found->name, "Table A2");
  EXPECT_EQ(found->card_json, R"({"items":[]})");
  EXPECT_EQ(found->token_id, std::optional<Id>(5));
  EXPECT_FALSE(found->created_at.empty());
  const auto without_token = read([&](Connection& c) { return find_trainer_card(c, b); });
  ASSERT_TRUE(without_token);
  EXPECT_FALSE(without_token->token_id);

  EXPECT_FALSE(read([&](Connection& c) { return find_trainer_card(c, elsewhere + 100); }));
  const auto mine = read([&](Connection& c) { return trainer_cards(c, trainer_); });
  ASSERT_EQ(mine.size(), 2u) << "only this trainer's";
  EXPECT_EQ(mine[0].id, a);
  EXPECT_EQ(mine[1].id, b);
  const auto theirs = read([&](Connection& c) { return trainer_cards(c, other_); });
  ASSERT_EQ(theirs.size(), 1u);
  EXPECT_EQ(theirs[0].id, elsewhere);
  EXPECT_TRUE(read([&](Connection& c) { return trainer_cards(c, other_ + 100); }).empty());
}

TEST_F(TrainerSessionStore, ACardNeedsATrainer) {
  EXPECT_ANY_THROW(write([&](Connection& c) {
    return insert_trainer_card(c, other_ + 100, "orphan", "{}", std::nullopt);
  })) << "the trainer is a foreign key";
}

TEST_F(TrainerSessionStore, ASessionIsInsertedWaitingSetFlyingAndEndedOnce) {
  const Id id = write([&](Connection& c) { return insert_trainer_session(c, trainer_, R"({"seed":7})", 3); });
  auto s = read([&](Connection& c) { return find_trainer_session(c, id); });
  ASSERT_TRUE(s);
  EXPECT_EQ(s->id, id);
  EXPECT_EQ(s->trainer_id, trainer_);
  EXPECT_EQ(s->state, TrainerSessionState::waiting);
  EXPECT_EQ(s->setup_json, R"({"seed":7})");
  EXPECT_EQ(s->token_id, std::optional<Id>(3));
  EXPECT_FALSE(s->end_reason);
  EXPECT_FALSE(s->simulation_id);
  EXPECT_FALSE(s->verdict_json);
  EXPECT_FALSE(s->ended_at);
  EXPECT_FALSE(s->created_at.empty());

  write([&](Connection& c) { set_trainer_session_flying(c, id); });
  EXPECT_EQ(read([&](Connection& c) { return find_trainer_session(c, id); })->state, TrainerSessionState::flying);

  const Id sim = write([&](Connection& c) { return insert_simulation(c, std::nullopt, "{}", 3, trainer_); });
  write([&](Connection& c) { end_trainer_session(c, id, "closed", sim, std::string(R"({"passed":true})")); });
  s = read([&](Connection& c) { return find_trainer_session(c, id); });
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, TrainerSessionState::ended);
  EXPECT_EQ(s->end_reason, std::optional<std::string>("closed"));
  EXPECT_EQ(s->simulation_id, std::optional<Id>(sim));
  EXPECT_EQ(s->verdict_json, std::optional<std::string>(R"({"passed":true})"));
  ASSERT_TRUE(s->ended_at);
  EXPECT_GE(*s->ended_at, s->created_at) << "ISO-8601 UTC times compare as text";

  // Ended is final: a second end, a late "flying" and the start's clean-up leave it.
  write([&](Connection& c) { end_trainer_session(c, id, "vanished", std::nullopt, std::nullopt); });
  write([&](Connection& c) { set_trainer_session_flying(c, id); });
  EXPECT_EQ(write([&](Connection& c) { return end_stale_trainer_sessions(c, "shutdown"); }), 0);
  const auto again = read([&](Connection& c) { return find_trainer_session(c, id); });
  EXPECT_EQ(again->state, TrainerSessionState::ended);
  EXPECT_EQ(again->end_reason, std::optional<std::string>("closed"));
  EXPECT_EQ(again->simulation_id, std::optional<Id>(sim));
  EXPECT_EQ(again->verdict_json, s->verdict_json);
  EXPECT_EQ(again->ended_at, s->ended_at);
}

TEST_F(TrainerSessionStore, ASessionThatNeverFlewEndsWithoutASimulation) {
  const Id id = write([&](Connection& c) { return insert_trainer_session(c, trainer_, "{}", std::nullopt); });
  write([&](Connection& c) { end_trainer_session(c, id, "expired", std::nullopt, std::nullopt); });
  const auto s = read([&](Connection& c) { return find_trainer_session(c, id); });
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, TrainerSessionState::ended);
  EXPECT_EQ(s->end_reason, std::optional<std::string>("expired"));
  EXPECT_FALSE(s->simulation_id);
  EXPECT_FALSE(s->verdict_json);
  EXPECT_FALSE(s->token_id);
}

TEST_F(TrainerSessionStore, SessionsLeftLiveAreEndedAtStartAndTheEndedAreLeft) {
  const Id waiting = write([&](Connection& c) { return insert_trainer_session(c, trainer_, "{}", std::nullopt); });
  const Id flying = write([&](Connection& c) { return insert_trainer_session(c, trainer_, "{}", std::nullopt); });
  const Id ended = write([&](Connection& c) { return insert_trainer_session(c, other_, "{}", std::nullopt); });
  write([&](Connection& c) {
    set_trainer_session_flying(c, flying);
    end_trainer_session(c, ended, "ground", std::nullopt, std::nullopt);
  });
  EXPECT_EQ(write([&](Connection& c) { return end_stale_trainer_sessions(c, "shutdown"); }), 2);
  for (const Id id : {waiting, flying}) {
    const auto s = read([&](Connection& c) { return find_trainer_session(c, id); });
    EXPECT_EQ(s->state, TrainerSessionState::ended) << id;
    EXPECT_EQ(s->end_reason, std::optional<std::string>("shutdown")) << id;
    EXPECT_TRUE(s->ended_at) << id;
    EXPECT_FALSE(s->simulation_id) << "nothing was kept: the daemon stopped without keeping it";
  }
  EXPECT_EQ(read([&](Connection& c) { return find_trainer_session(c, ended); })->end_reason,
            std::optional<std::string>("ground"));
  EXPECT_EQ(write([&](Connection& c) { return end_stale_trainer_sessions(c, "shutdown"); }), 0) << "nothing left";
}

TEST_F(TrainerSessionStore, RecentSessionsAreNewestFirstUpToTheLimit) {
  std::vector<Id> ids;
  for (int i = 0; i < 5; ++i) {
    ids.push_back(write([&](Connection& c) { return insert_trainer_session(c, trainer_, "{}", std::nullopt); }));
  }
  const auto three = read([&](Connection& c) { return recent_trainer_sessions(c, 3); });
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[0].id, ids[4]);
  EXPECT_EQ(three[1].id, ids[3]);
  EXPECT_EQ(three[2].id, ids[2]);
  EXPECT_EQ(read([&](Connection& c) { return recent_trainer_sessions(c, 100); }).size(), 5u);
  EXPECT_FALSE(read([&](Connection& c) { return find_trainer_session(c, ids.back() + 1); }));
}

TEST_F(TrainerSessionStore, StateNamesAreTheSchemas) {
  EXPECT_EQ(name(TrainerSessionState::waiting), "waiting");
  EXPECT_EQ(name(TrainerSessionState::flying), "flying");
  EXPECT_EQ(name(TrainerSessionState::ended), "ended");
}

TEST_F(TrainerSessionStore, DeletingTheSimulationLeavesTheSessionWithoutOne) {
  const Id id = write([&](Connection& c) { return insert_trainer_session(c, trainer_, "{}", std::nullopt); });
  const Id sim = write([&](Connection& c) { return insert_simulation(c, std::nullopt, "{}", std::nullopt, trainer_); });
  write([&](Connection& c) { end_trainer_session(c, id, "ended", sim, std::nullopt); });
  write([&](Connection& c) { c.exec("DELETE FROM simulation WHERE id = " + std::to_string(sim)); });
  const auto s = read([&](Connection& c) { return find_trainer_session(c, id); });
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->simulation_id) << "ON DELETE SET NULL";
  EXPECT_EQ(s->state, TrainerSessionState::ended);
}

}  // namespace rotary::trainer_session_store_tests

// A trainer session as it is kept (issue 17, server/trainers/session_record): its
// request is a trainer simulation request whose control knots fly the session again,
// its metrics carry the trainer's and the session's members, and with a card item
// the verdict judges the items of that item's flight.
#include <gtest/gtest.h>

#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "analysis/trainer/trainer_acceptance.hpp"
#include "server/json/input_error.hpp"
#include "server/simulations/history_codec.hpp"
#include "server/store/store.hpp"
#include "server/store/trainer_repository.hpp"
#include "server/trainers/session_record.hpp"
#include "server/trainers/trainer_card_json.hpp"
#include "server/trainers/trainer_flight_request.hpp"
#include "tests/unit/trainers/trainer_test_data.hpp"

namespace rotary::session_record_tests {

using analysis::TrainerPhase;
using simulations::HistoryRow;
using trainers::SessionEnd;
using trainers::TrainerSession;

constexpr double frame_s = 1.0 / 60.0;

trainers::TrainerSessionInputs inputs() {
  trainers::TrainerSessionInputs in;
  in.parameters = trainer_test::ta4j_document().parameters;
  in.loading = {true, 3000.0};
  in.start.trim_deg = 4.0;
  in.seed = 9;
  return in;
}

trainers::SessionFacts facts_of(const trainers::TrainerSessionInputs& in, store::Id trainer_id) {
  return {42, trainer_id, in.seed, in.loading, in.start};
}

void control(TrainerSession& s, const std::string& frame) {
  const auto error = s.on_control(frame);
  ASSERT_FALSE(error) << frame << ": " << boost::json::serialize(*error);
}

// A student's flight, the caller's clock going in steps that are not whole frames
// (the stepping thread is woken late now and then): a trim change, an entry (rudder,
// then the stick aft a moment later), a lateral input, several control frames between
// two steps (only the last counts), changes on consecutive frames, the recovery
// controls after some turns, neutral controls once the turn stops, and a pull-out.
struct Flown {
  double departure_at_s = -1.0;
  double recovery_sent_at_s = -1.0;
};

Flown fly_student(TrainerSession& s) {
  Flown f;
  double now = 0.0;
  const auto until = [&](double t) {
    while (now < t && s.ended() == SessionEnd::none) {
      now += 0.37;
      s.advance_to(now);
      if (f.departure_at_s < 0.0 && s.state().phase != TrainerPhase::normal) f.departure_at_s = s.state().t_s;
    }
  };
  until(1.0);
  control(s, R"({"trim_deg": 3.5, "seq": 1})");
  until(2.0);
  control(s, R"({"rudder": 0.5, "seq": 2})");
  control(s, R"({"rudder": 1, "seq": 3})");  // the latest wins
  s.advance_to(now += frame_s);
  control(s, R"({"stick_longitudinal": 0.5})");
  s.advance_to(now += frame_s);  // consecutive frames with new controls
  control(s, R"({"stick_longitudinal": 1})");
  until(now + 3.0);
  control(s, R"({"stick_lateral": -0.333})");
  // Until the spin has developed and turned a while (or 60 s: no departure).
  while (now < 60.0 &&
         (s.state().phase == TrainerPhase::normal || std::abs(s.state_frame().at("turns").to_number<double>()) < 4.0)) {
    until(now + 0.5);
  }
  f.recovery_sent_at_s = s.state().t_s;
  control(s, R"({"rudder": -1, "stick_lateral": 1, "stick_longitudinal": 0})");
  const double recovery_deadline = now + 30.0;
  while (now < recovery_deadline && s.state().phase != TrainerPhase::normal) until(now + 0.5);
  control(s, R"({"rudder": 0, "stick_lateral": 0, "stick_longitudinal": 0.4, "trim_deg": 4})");
  until(now + 6.0);
  s.end(SessionEnd::ended);
  return f;
}

// The TA-4J stored as the daemon stores it, so the request can be prepared as
// POST /api/v1/simulations prepares it.
struct StoredTrainer {
  store::Store store{{":memory:"}};
  store::Id id = 0;
  StoredTrainer() {
    const std::string text = boost::json::serialize(trainer_test::load_json("data/trainers/ta4j.json"));
    id = store.write([&](store::Connection& c) {
      return store::insert_trainer(c, {"TA-4J", std::nullopt, text, std::nullopt, std::nullopt, std::nullopt});
    });
  }
};

// The row of `rows` at time t (to a microsecond), or null.
const HistoryRow* row_at(const std::vector<HistoryRow>& rows, double t) {
  const auto it =
      std::lower_bound(rows.begin(), rows.end(), t - 1e-6, [](const HistoryRow& r, double x) { return r[0] < x; });
  return it != rows.end() && std::abs((*it)[0] - t) <= 1e-6 ? &*it : nullptr;
}

std::size_t column(std::string_view name) {
  const auto it = std::find(simulations::history_columns.begin(), simulations::history_columns.end(), name);
  return static_cast<std::size_t>(it - simulations::history_columns.begin());
}

TEST(SessionRecord, TheRequestsKnotsFlyTheSessionAgain) {
  StoredTrainer trainer;
  const auto in = inputs();
  TrainerSession s(in);
  const Flown flown = fly_student(s);
  ASSERT_GT(flown.departure_at_s, 0.0) << "the student's entry departed";
  ASSERT_EQ(s.ended(), SessionEnd::ended);
  const auto kept = trainers::keep_session(s, facts_of(in, trainer.id), std::nullopt);

  // A valid trainer simulation request, prepared as the route prepares one.
  const auto request = boost::json::parse(kept.request_json);
  ASSERT_TRUE(trainers::is_trainer_request(request)) << kept.request_json.substr(0, 300);
  simulations::PreparedSimulation prepared;
  try {
    prepared = trainer.store.read([&](store::Connection& c) { return trainers::prepare_trainer_flight(c, request); });
  } catch (const json::FieldError& e) {
    FAIL() << "the kept request is refused at " << e.field() << ": " << e.what();
  }
  ASSERT_TRUE(prepared.trainer);
  const auto& job = *prepared.trainer;
  EXPECT_EQ(job.trainer_id, trainer.id);
  EXPECT_EQ(job.seed, in.seed);
  EXPECT_EQ(job.spec.loading.tanks, in.loading.tanks);
  EXPECT_EQ(job.spec.loading.external_fuel_lb, in.loading.external_fuel_lb);
  EXPECT_EQ(job.spec.start.trim_deg, in.start.trim_deg);
  EXPECT_EQ(job.spec.start.ias_kt, in.start.ias_kt);
  EXPECT_NEAR(job.spec.duration_s, s.state().t_s, 1e-9) << "as long as the session flew";
  EXPECT_FALSE(job.spec.stop_after_recovery_s) << "a replay flies the whole session";

  // One knot per change at frame resolution, in increasing time: a change at frame k
  // is held from the knot before until frame k - 1, so every knot's time is a whole
  // number of frames.
  const auto& knots = request.at("controls").as_array();
  ASSERT_GE(knots.size(), 8u) << "trim, rudder, stick (twice), lateral, recovery, neutral: each a knot (and holds)";
  EXPECT_EQ(knots.front().at("t_s").to_number<double>(), 0.0);
  EXPECT_TRUE(knots.front().as_object().contains("trim_deg")) << "the first knot gives the trim";
  for (std::size_t i = 0; i < knots.size(); ++i) {
    const double t = knots[i].at("t_s").to_number<double>();
    EXPECT_NEAR(t / frame_s, std::round(t / frame_s), 1e-6) << "knot " << i << " at " << t << " s";
    if (i > 0) {
      EXPECT_GT(t, knots[i - 1].at("t_s").to_number<double>()) << "knot " << i;
    }
  }
  std::size_t trims = 0;
  for (const auto& k : knots) trims += k.as_object().contains("trim_deg") ? 1 : 0;
  EXPECT_EQ(trims, 3u) << "trim_deg only where it changed: the start's 4, 3.5, then 4 again";
  // The rudder 0.5 of seq 2 was replaced before a frame flew it: no knot has it.
  for (const auto& k : knots) EXPECT_NE(k.at("rudder").to_number<double>(), 0.5);

  // Flown again as the simulation service flies it.
  analysis::TrainerContext ctx;
  ctx.parameters = &job.parameters;
  const auto replay = simulations::rows_of(analysis::fly_spec(ctx, job.spec, job.seed));
  const auto& session = s.history();
  ASSERT_GE(session.size(), 100u);
  // The replay is worth comparing: the session spun and recovered.
  std::set<double> phases_flown;
  for (const auto& r : session) phases_flown.insert(r[simulations::phase_column]);
  for (const auto p : {TrainerPhase::entry, TrainerPhase::developed, TrainerPhase::recovery}) {
    EXPECT_TRUE(phases_flown.contains(static_cast<double>(p))) << analysis::trainer_phase_name(p);
  }
  EXPECT_EQ(session.back()[simulations::phase_column], static_cast<double>(TrainerPhase::normal)) << "recovered";

  // The tolerance: the session applies a change from the frame after it arrived and
  // its knots say so at frame resolution; the replay ramps to each knot over the one
  // frame before it, so it flies the same controls frame by frame, or (where a knot's
  // time rounds the other way) one frame late. A state one frame late differs from
  // the session's by at most what the session itself changes in a frame, which is
  // less than what it changes from one history row (three frames) to the next: each
  // column of each row is allowed that much.
  const char* columns[] = {"altitude_m", "velocity_m_s", "alpha_deg", "beta_deg",    "phi_deg",    "theta_deg",
                           "p_rad_s",    "q_rad_s",      "r_rad_s",   "omega_rad_s", "de_deg",     "da_deg",
                           "dr_deg",     "load_factor",  "aoa_units", "ias_kt",      "turn_needle"};
  std::size_t matched = 0;
  std::size_t phases_differ = 0;
  for (std::size_t i = 1; i + 1 < session.size(); ++i) {
    const HistoryRow* r = row_at(replay, session[i][0]);
    if (r == nullptr) continue;
    ++matched;
    for (const char* name : columns) {
      const auto j = column(name);
      const double change =
          std::max(std::abs(session[i + 1][j] - session[i][j]), std::abs(session[i][j] - session[i - 1][j]));
      EXPECT_LE(std::abs((*r)[j] - session[i][j]), change + 1e-9 * (1.0 + std::abs(session[i][j])))
          << name << " at t " << session[i][0] << " s: replay " << (*r)[j] << ", session " << session[i][j];
    }
    const auto p = simulations::phase_column;
    if ((*r)[p] != session[i][p]) {
      ++phases_differ;
      EXPECT_TRUE((*r)[p] == session[i - 1][p] || (*r)[p] == session[i + 1][p])
          << "the phase at t " << session[i][0] << " s is one a row away from the session's";
    }
  }
  EXPECT_GE(matched, session.size() - 3) << "every row but the first and the last two is in the replay";
  EXPECT_LE(phases_differ, 4u)
      << "phases differ only at a transition (four in this flight: entry, developed, recovery, normal)";
  // The replay departs within a frame of the session.
  const auto phase = simulations::phase_column;
  const auto first_departed = [&](const std::vector<HistoryRow>& rows) {
    for (const auto& r : rows)
      if (r[phase] != static_cast<double>(TrainerPhase::normal)) return r[0];
    return -1.0;
  };
  EXPECT_NEAR(first_departed(replay), first_departed(session), 0.05 + frame_s) << "within a row and a frame";
  EXPECT_NEAR(replay.back()[0], session.back()[0], 0.05 + 1e-9) << "as long as the session";
}

TEST(SessionRecord, TheMetricsHaveTheTrainersAndTheSessionsMembersAndTheHistoryIsTheSessions) {
  const auto in = inputs();
  TrainerSession s(in);
  fly_student(s);
  const auto kept = trainers::keep_session(s, facts_of(in, 7), std::nullopt);
  const auto metrics = boost::json::parse(kept.metrics_json);

  const auto& trainer = metrics.at("trainer");
  EXPECT_EQ(trainer.at("trainer_id").to_number<std::int64_t>(), 7);
  EXPECT_EQ(trainer.at("seed").to_number<std::int64_t>(), 9);
  EXPECT_EQ(trainer.at("frames").to_number<std::int64_t>(), static_cast<std::int64_t>(s.frames()));
  ASSERT_TRUE(trainer.at("departure_at_s").is_number());
  EXPECT_EQ(trainer.at("departure_at_s").to_number<double>(), *s.notes().departure_at_s);
  EXPECT_EQ(trainer.at("side"), "right") << "full right rudder";
  EXPECT_TRUE(trainer.at("events").is_array());
  EXPECT_EQ(metrics.at("stopped"), "ended") << "the session's end reason";

  const auto& session = metrics.at("session");
  EXPECT_EQ(session.at("id").to_number<std::int64_t>(), 42);
  EXPECT_EQ(session.at("end_reason"), "ended");
  EXPECT_EQ(session.at("frames").to_number<std::int64_t>(), static_cast<std::int64_t>(s.frames()));
  EXPECT_EQ(session.at("frozen_s").to_number<double>(), 0.0);
  EXPECT_EQ(session.at("resets").to_number<std::int64_t>(), 0);
  EXPECT_TRUE(session.at("card").is_null());
  EXPECT_TRUE(session.at("verdict").is_null());
  EXPECT_FALSE(kept.verdict);

  ASSERT_EQ(kept.rows, static_cast<std::int64_t>(s.history().size()));
  const auto rows = simulations::unpack_history(kept.history, kept.rows);
  EXPECT_TRUE(simulations::is_trainer_history(rows));
  EXPECT_EQ(rows, s.history()) << "the session's own rows, at 20 rows/s";
  EXPECT_NEAR(rows[1][0] - rows[0][0], 0.05, 1e-9);
}

TEST(SessionRecord, FrozenTimeAndResetsAreCounted) {
  const auto in = inputs();
  TrainerSession s(in);
  control(s, R"({"stick_longitudinal": 1, "rudder": 1})");
  double now = 0.0;
  while (s.state().phase == TrainerPhase::normal && now < 60.0) s.advance_to(now += 0.5);
  ASSERT_NE(s.state().phase, TrainerPhase::normal);
  s.set_frozen(true, now);
  s.set_frozen(false, now += 2.5);
  s.advance_to(now += 3.0);
  ASSERT_TRUE(s.reset_to_entry());
  s.advance_to(now += 1.0);
  s.end(SessionEnd::closed);
  const auto metrics = boost::json::parse(trainers::keep_session(s, facts_of(in, 1), std::nullopt).metrics_json);
  EXPECT_NEAR(metrics.at("session").at("frozen_s").to_number<double>(), 2.5, 1e-9);
  EXPECT_EQ(metrics.at("session").at("resets").to_number<std::int64_t>(), 1);
  EXPECT_EQ(metrics.at("session").at("end_reason"), "closed");
}

analysis::TrainerCard table_a2() {
  return trainers::read_trainer_card(trainer_test::load_json("data/cards/ta4j-table-a2.json"));
}

TEST(SessionRecord, WithACardItemTheVerdictJudgesTheItemsOfItsFlight) {
  const auto card = table_a2();
  const auto item = trainers::card_item_of(2, card, "3");
  EXPECT_EQ(item.flight, "classic-right");
  EXPECT_EQ(item.item, "3");

  // The card's items flown on classic-right, from the card itself; and as the
  // contract names them.
  std::set<std::string> expected;
  std::size_t checks = 0;
  for (std::size_t i = 0; i < card.card.items.size(); ++i) {
    if (card.item_flights[i] != "classic-right") continue;
    expected.insert(card.card.items[i].id);
    checks += card.card.items[i].checks.size();
  }
  EXPECT_EQ(expected, (std::set<std::string>{"1", "1 (after the roll)", "2", "3", "3 (attitude)", "3 (dive)"}));

  const auto in = inputs();
  TrainerSession s(in);
  fly_student(s);
  const auto kept = trainers::keep_session(s, facts_of(in, 1), item);
  ASSERT_TRUE(kept.verdict);
  const auto& v = *kept.verdict;
  EXPECT_EQ(v.at("card_id").to_number<std::int64_t>(), 2);
  EXPECT_EQ(v.at("item"), "3");
  EXPECT_EQ(v.at("flight"), "classic-right");
  EXPECT_EQ(v.at("name").as_string(), card.card.name);
  std::set<std::string> judged;
  std::vector<std::string> in_order;
  std::size_t checks_judged = 0;
  bool all_passed = true;
  for (const auto& i : v.at("items").as_array()) {
    judged.insert(std::string(i.at("id").as_string()));
    in_order.emplace_back(i.at("id").as_string());
    checks_judged += i.at("checks").as_array().size();
    all_passed = all_passed && i.at("passed").as_bool();
    for (const auto& c : i.at("checks").as_array()) {
      EXPECT_TRUE(c.as_object().contains("measured")) << i.at("id");
      EXPECT_EQ(c.as_object().contains("why"), !c.at("passed").as_bool()) << "a failed check says why";
    }
  }
  EXPECT_EQ(judged, expected) << "exactly the items of item 3's flight";
  EXPECT_EQ(in_order.size(), expected.size()) << "each once";
  EXPECT_EQ(checks_judged, checks);
  EXPECT_EQ(v.at("checks_passed").to_number<std::size_t>() + v.at("checks_failed").to_number<std::size_t>(), checks);
  EXPECT_EQ(v.at("passed").as_bool(), all_passed);

  const auto metrics = boost::json::parse(kept.metrics_json);
  EXPECT_EQ(metrics.at("session").at("verdict"), boost::json::value(v));
  const auto& shown = metrics.at("session").at("card");
  EXPECT_EQ(shown.at("item"), "3");
  EXPECT_EQ(shown.at("flight"), "classic-right");
  EXPECT_EQ(shown.at("card_id").to_number<std::int64_t>(), 2);
  EXPECT_EQ(shown.at("checks").as_array().size(), 1u) << "item 3 checks turns_to_recover";
  // The technique: the notes of the flight's steps.
  EXPECT_EQ(shown.at("technique").as_array().size(), card.flights.at("classic-right").steps.size());
}

TEST(SessionRecord, AnItemOnAnotherFlightIsJudgedWithItsFlightsItems) {
  const auto item = trainers::card_item_of("generated", table_a2(), "9");
  EXPECT_EQ(item.flight, "forward-elevator");
  const auto in = inputs();
  TrainerSession s(in);
  s.advance_to(2.0);
  s.end(SessionEnd::ended);
  const auto kept = trainers::keep_session(s, facts_of(in, 1), item);
  ASSERT_TRUE(kept.verdict);
  const auto& items = kept.verdict->at("items").as_array();
  ASSERT_EQ(items.size(), 1u) << "item 9 is the only item of forward-elevator";
  EXPECT_EQ(items[0].at("id"), "9");
  EXPECT_EQ(kept.verdict->at("card_id"), "generated");
}

TEST(SessionRecord, AnUnknownCardItemIsAFieldError) {
  try {
    (void)trainers::card_item_of(2, table_a2(), "99");
    FAIL() << "no item 99 on Table A2";
  } catch (const json::FieldError& e) {
    EXPECT_EQ(e.field(), "card.item");
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)trainers::card_item_of(2, table_a2(), ""), json::FieldError);
  EXPECT_THROW((void)trainers::card_item_of(2, table_a2(), "3 "), json::FieldError) << "ids match exactly";
}

// Sessions that end as soon as their spin begins: kept like any other (their metrics
// measure what there is). The history has a row every third frame, so whether a
// departure's frame is a row depends on where it falls: a start airspeed is looked
// for that gives the case (the flights are deterministic).
struct Departed {
  std::unique_ptr<TrainerSession> session;
  trainers::TrainerSessionInputs in;
};

// Full aft stick and full right rudder from the start, stepped frame by frame to the
// departure; `row_aligned`: whether the departure's frame is one of the history's rows.
std::optional<Departed> depart(bool row_aligned) {
  for (double ias_kt = 140.0; ias_kt <= 180.0; ias_kt += 1.0) {
    Departed d;
    d.in.parameters = trainer_test::ta4j_document().parameters;
    d.in.start.ias_kt = ias_kt;
    d.session = std::make_unique<TrainerSession>(d.in);
    auto& s = *d.session;
    EXPECT_FALSE(s.on_control(R"({"stick_longitudinal": 1, "rudder": 1})"));
    double now = 0.0;
    while (s.state().phase == TrainerPhase::normal && now < 30.0) s.advance_to(now += frame_s);
    if (s.state().phase != TrainerPhase::entry) continue;
    if ((s.frames() % 3 == 0) == row_aligned) return d;
  }
  return std::nullopt;
}

bool has_entry_row(const TrainerSession& s) {
  return std::any_of(s.history().begin(), s.history().end(), [](const HistoryRow& r) {
    return r[simulations::phase_column] == static_cast<double>(TrainerPhase::entry);
  });
}

// The pilot closes the socket on the frame the spin began.
TEST(SessionRecord, ASessionEndedOnItsDeparturesFrameIsKept) {
  auto d = depart(true);
  ASSERT_TRUE(d) << "no seed departs on a history row";
  auto& s = *d->session;
  ASSERT_TRUE(has_entry_row(s));
  ASSERT_EQ(s.history().back()[simulations::phase_column], static_cast<double>(TrainerPhase::entry))
      << "the departure is the last row";
  s.end(SessionEnd::closed);
  std::optional<trainers::KeptSession> kept;
  try {
    kept = trainers::keep_session(s, facts_of(d->in, 1), std::nullopt);
  } catch (const std::exception& e) {
    FAIL() << "a session that flew could not be kept (" << d->in.start.ias_kt << " KIAS start, " << s.frames()
           << " frames): " << e.what();
  }
  EXPECT_EQ(boost::json::parse(kept->metrics_json).at("session").at("end_reason"), "closed");
  EXPECT_EQ(kept->rows, static_cast<std::int64_t>(s.history().size()));
}

// The instructor resets a spin whose entry no row caught (it lasted less than a row:
// the pilot recovered at once), with the session frozen, and it ends before another
// frame: the reset's row is the only one in the entry phase.
TEST(SessionRecord, ASessionEndedRightAfterAResetToAnEntryNoRowCaughtIsKept) {
  auto d = depart(false);
  ASSERT_TRUE(d) << "no seed departs between two history rows";
  auto& s = *d->session;
  double now = s.state().t_s;
  ASSERT_FALSE(s.on_control(R"({"stick_longitudinal": 0, "rudder": -1, "stick_lateral": 1})"));
  s.advance_to(now += frame_s);                              // the recovery begins: the entry lasted one frame
  while (s.frames() % 3 == 0) s.advance_to(now += frame_s);  // the reset between two rows
  ASSERT_NE(s.state().phase, TrainerPhase::entry);
  ASSERT_FALSE(has_entry_row(s)) << "the precondition: no row in the entry phase";
  s.set_frozen(true, now);
  ASSERT_TRUE(s.reset_to_entry());
  ASSERT_TRUE(has_entry_row(s)) << "the reset's row";
  s.end(SessionEnd::ended);
  std::optional<trainers::KeptSession> kept;
  try {
    kept = trainers::keep_session(s, facts_of(d->in, 1), std::nullopt);
  } catch (const std::exception& e) {
    FAIL() << "a session that flew could not be kept (" << d->in.start.ias_kt << " KIAS start): " << e.what();
  }
  const auto metrics = boost::json::parse(kept->metrics_json);
  EXPECT_EQ(metrics.at("session").at("resets").to_number<std::int64_t>(), 1);
  EXPECT_EQ(metrics.at("session").at("end_reason"), "ended");
}

}  // namespace rotary::session_record_tests

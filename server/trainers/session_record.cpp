#include "server/trainers/session_record.hpp"

#include "analysis/simulation/spin_test_card.hpp"
#include "server/json/field_reader.hpp"
#include "server/json/json_text.hpp"
#include "server/simulations/card_json.hpp"
#include "server/simulations/metrics_json.hpp"
#include "server/simulations/simulation_service.hpp"
#include "server/trainers/trainer_card_json.hpp"

namespace rotary::trainers {
namespace {

boost::json::object check_json(const analysis::CardCheck& c) {
  boost::json::object o{{"quantity", c.quantity}, {"min", json::or_null(c.min)}, {"max", json::or_null(c.max)}};
  if (c.equals) o["equals"] = *c.equals;
  return o;
}

// The items of the card flown on `flight`, as a card of their own.
analysis::TestCard items_of_flight(const analysis::TrainerCard& c, const std::string& flight) {
  analysis::TestCard out{c.card.name, c.card.notes, {}};
  for (std::size_t i = 0; i < c.card.items.size(); ++i) {
    if (c.item_flights[i] == flight) out.items.push_back(c.card.items[i]);
  }
  return out;
}

// What a replay flies: the request of a trainer flight with the session's controls
// as knots (a simulation flies at most 600 s: a longer session replays its first 600).
boost::json::object replay_request(const TrainerSession& s, const SessionFacts& f) {
  auto knots = s.control_knots();
  boost::json::object o{{"dynamics",
                         {{"kind", "trainer"},
                          {"trainer_id", f.trainer_id},
                          {"seed", f.seed},
                          {"loading", trainers::to_json(f.loading)}}},
                        {"start", trainers::to_json(f.start)},
                        {"duration_s", std::clamp(s.state().t_s, 1.0 / 60.0, 600.0)},
                        {"stop_after_recovery_s", nullptr}};
  // The recovery input: the last change of the controls at or before the model's
  // recovery began (a replay marks the first knot at or after recovery_at_s).
  if (const auto rec = s.notes().recovery_at_s) {
    double at = -1.0;
    for (const auto& k : knots) {
      const double t = k.as_object().at("t_s").to_number<double>();
      if (t <= *rec + 1e-9) at = t;
    }
    if (at >= 0.0) o["recovery_at_s"] = at;
  }
  o["controls"] = std::move(knots);
  return o;
}

}  // namespace

SessionCardItem card_item_of(boost::json::value card_id, analysis::TrainerCard card, const std::string& item) {
  for (std::size_t i = 0; i < card.card.items.size(); ++i) {
    if (card.card.items[i].id == item) {
      std::string flight = card.item_flights[i];
      return {std::move(card_id), item, std::move(card), std::move(flight)};
    }
  }
  throw json::FieldError("card.item", "the card has no item '" + item + "'");
}

boost::json::object to_json(const SessionCardItem& c) {
  const auto& cards = c.card.card.items;
  const auto it = std::find_if(cards.begin(), cards.end(), [&](const auto& i) { return i.id == c.item; });
  boost::json::array checks;
  for (const auto& k : it->checks) checks.push_back(check_json(k));
  boost::json::array technique;
  for (const auto& step : c.card.flights.at(c.flight).steps) {
    if (!step.note.empty()) technique.push_back(boost::json::string(step.note));
  }
  return {{"card_id", c.card_id},
          {"card_name", c.card.card.name},
          {"item", c.item},
          {"flight", c.flight},
          {"test_item", it->test_item},
          {"phase", it->phase},
          {"control_input", it->control_input},
          {"checks", std::move(checks)},
          {"technique", std::move(technique)}};
}

KeptSession keep_session(const TrainerSession& session, const SessionFacts& facts,
                         const std::optional<SessionCardItem>& card) {
  const auto& rows = session.history();
  const auto& notes = session.notes();
  const analysis::SpinMetrics spin = simulations::metrics_of(rows, notes.recovery_at_s);
  boost::json::object metrics = simulations::to_json(spin);
  simulations::add_trainer_flight(metrics, notes, facts.trainer_id, facts.seed, session_end_name(session.ended()));
  KeptSession out;
  if (card) {
    auto verdict = simulations::to_json(analysis::evaluate_card(items_of_flight(card->card, card->flight), spin));
    verdict["card_id"] = card->card_id;
    verdict["item"] = card->item;
    verdict["flight"] = card->flight;
    out.verdict = std::move(verdict);
  }
  metrics["session"] = {{"id", facts.session_id},
                        {"end_reason", session_end_name(session.ended())},
                        {"frames", session.frames()},
                        {"frozen_s", session.frozen_s()},
                        {"resets", session.resets()},
                        {"card", card ? boost::json::value(to_json(*card)) : boost::json::value(nullptr)},
                        {"verdict", out.verdict ? boost::json::value(*out.verdict) : boost::json::value(nullptr)}};
  out.request_json = json::to_json_text(replay_request(session, facts));
  out.metrics_json = json::to_json_text(metrics);
  out.history = simulations::pack_history(rows);
  out.rows = static_cast<std::int64_t>(rows.size());
  return out;
}

}  // namespace rotary::trainers

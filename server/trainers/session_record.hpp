#pragma once
// A trainer session as it is kept when it ends: a simulation like any trainer
// flight's (the history's rows, the metrics with their "trainer" member and a
// "session" member, and as its request the pilot's controls as knots, so that the
// request flies them again), and the verdict of the card item practised.
#include <boost/json/object.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/trainer/trainer_acceptance.hpp"
#include "server/store/records.hpp"
#include "server/trainers/trainer_session.hpp"

namespace rotary::trainers {

// The card item a session practises: its card (as stored, with its id: a number, or
// "generated" for a generated trainer's own) and the item's id.
struct SessionCardItem {
  boost::json::value card_id;
  std::string item;
  analysis::TrainerCard card;
  std::string flight;  // the item's flight: the items flown on it are judged together
};

// Throws json::FieldError("card.item") when the card has no such item.
SessionCardItem card_item_of(boost::json::value card_id, analysis::TrainerCard card, const std::string& item);
// {card_id, item, flight, test_item, phase, control_input, checks, technique: [the
// notes of the flight's steps]}: what the page shows before the flight.
boost::json::object to_json(const SessionCardItem& c);

struct SessionFacts {
  store::Id session_id = 0;
  store::Id trainer_id = 0;
  std::uint64_t seed = 1;
  analysis::TrainerLoading loading;
  analysis::TrainerStart start;
};

struct KeptSession {
  std::string request_json;
  std::string metrics_json;
  std::vector<std::uint8_t> history;  // packed
  std::int64_t rows = 0;
  std::optional<boost::json::object> verdict;  // with a card item
};

// `session` must have ended.
KeptSession keep_session(const TrainerSession& session, const SessionFacts& facts,
                         const std::optional<SessionCardItem>& card);

}  // namespace rotary::trainers

// Spin trainers (issue 16): parameter sets stored like other definitions, their
// acceptance cards flown for a number of seeds, and trainers generated from an
// aircraft's data (a job: its 6-DOF flights, the fit, the card). Trainer flights are
// simulations (handlers_simulations.cpp, "dynamics": {"kind": "trainer"}).
#include <boost/json/parse.hpp>

#include "analysis/trainer/sixdof_normal_flight.hpp"
#include "server/api/handler_support.hpp"
#include "server/api/json_input.hpp"
#include "server/api/services.hpp"
#include "server/json/field_reader.hpp"
#include "server/json/json_text.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/require.hpp"
#include "server/store/store.hpp"
#include "server/store/trainer_repository.hpp"
#include "server/store/trainer_session_repository.hpp"
#include "server/trainers/trainer_card_json.hpp"
#include "server/trainers/trainer_flight_request.hpp"
#include "server/trainers/trainer_service.hpp"

namespace rotary::api {
namespace {

using store::Id;

// A whole card at 20 seeds flies in a second on the jet model; bounded so that one
// request cannot hold a handler for minutes.
constexpr std::size_t max_seeds = 100;
constexpr std::size_t max_flights_flown = 2000;

boost::json::object summary(const store::TrainerRecord& r) {
  const auto params = boost::json::parse(r.parameters_json);
  const auto& normal = params.at("normal_flight").at("kind");
  return {{"id", r.id},
          {"name", r.name},
          {"aircraft_id", json::or_null(r.aircraft_id)},
          {"normal_flight", normal},
          {"generated", r.provenance_json.has_value()},
          {"created_at", r.created_at}};
}

Response create_trainer(Services& s, const RouteContext& ctx) {
  const auto body = parse_json_body(ctx.http);
  const auto doc = trainers::read_trainer(body);
  const std::string text = json::to_json_text(trainers::to_json(doc));
  const Id id = s.store.write([&](store::Connection& c) {
    if (doc.aircraft_id && !store::find_aircraft(c, *doc.aircraft_id)) {
      throw json::FieldError("normal_flight.aircraft_id",
                             "aircraft " + std::to_string(*doc.aircraft_id) + " does not exist");
    }
    return store::insert_trainer(c, {doc.parameters.name, doc.aircraft_id, text, std::nullopt, std::nullopt,
                                     ctx.principal ? std::optional<Id>(ctx.principal->token_id) : std::nullopt});
  });
  return created({{"id", id}, {"name", doc.parameters.name}}, "/api/v1/trainers/" + std::to_string(id));
}

Response list_trainers(Services& s, const RouteContext&) {
  return s.store.read([&](store::Connection& c) {
    boost::json::array items;
    for (const auto& r : store::list_trainers(c)) items.push_back(summary(r));
    return json_response(200, boost::json::object{{"trainers", std::move(items)}});
  });
}

Response show_trainer(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](store::Connection& c) {
    const auto r = store::require(store::find_trainer(c, id), "trainer", id);
    boost::json::object o = summary(r);
    o["parameters"] = boost::json::parse(r.parameters_json);
    o["provenance"] = r.provenance_json ? boost::json::parse(*r.provenance_json) : boost::json::value(nullptr);
    o["card"] = r.card_json ? boost::json::parse(*r.card_json) : boost::json::value(nullptr);
    return json_response(200, o);
  });
}

// An acceptance card kept with its trainer, for the cockpit page to offer its items.
Response add_card(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  const auto card = trainers::read_trainer_card(body);
  const std::string text = json::to_json_text(body);
  const Id card_id = s.store.write([&](store::Connection& c) {
    (void)store::require(store::find_trainer(c, id), "trainer", id);
    return store::insert_trainer_card(c, id, card.card.name, text,
                                      ctx.principal ? std::optional<Id>(ctx.principal->token_id) : std::nullopt);
  });
  return created({{"id", card_id}, {"name", card.card.name}}, "/api/v1/trainers/" + std::to_string(id) + "/cards");
}

Response list_cards(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](store::Connection& c) {
    const auto trainer = store::require(store::find_trainer(c, id), "trainer", id);
    boost::json::array cards;
    if (trainer.card_json) {
      auto card = boost::json::parse(*trainer.card_json);
      const auto name = card.as_object().if_contains("name");
      cards.push_back({{"id", "generated"}, {"name", name ? *name : boost::json::value("generated")}, {"card", card}});
    }
    for (const auto& r : store::trainer_cards(c, id)) {
      cards.push_back({{"id", r.id}, {"name", r.name}, {"card", boost::json::parse(r.card_json)}});
    }
    return json_response(200, boost::json::object{{"cards", std::move(cards)}});
  });
}

std::vector<std::uint64_t> seeds_of(json::FieldReader& r) {
  std::vector<std::uint64_t> seeds;
  if (const auto* v = r.optional_value("seeds"); v != nullptr && v->is_array()) {
    const auto values = r.number_array("seeds", max_seeds);
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!(values[i] >= 0 && values[i] < 9e15 && std::trunc(values[i]) == values[i])) {
        throw json::FieldError("seeds[" + std::to_string(i) + "]", "must be a non-negative integer");
      }
      seeds.push_back(static_cast<std::uint64_t>(values[i]));
    }
    return seeds;
  }
  const auto n = ranged<std::int64_t>(r, "seeds", 20, 1, max_seeds);
  for (std::int64_t i = 1; i <= n; ++i) seeds.push_back(static_cast<std::uint64_t>(i));
  return seeds;
}

// {card: {…} (or "generated": the trainer's own), seeds: N (1…N) or [s, …]}.
Response acceptance(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  json::FieldReader r(body, "");
  const auto seeds = seeds_of(r);
  auto trainer = s.store.read([&](store::Connection& c) {
    if (!store::find_trainer(c, id)) store::throw_not_found("trainer", id);
    return trainers::load_trainer(c, id, "trainer");
  });
  const auto* card_value = r.optional_value("card");
  if (card_value == nullptr) throw json::FieldError("card", "is required (a trainer card, or \"generated\")");
  boost::json::value card_json = *card_value;
  if (card_value->is_string() && card_value->as_string() == "generated") {
    if (!trainer.record.card_json)
      throw json::FieldError("card", "trainer " + std::to_string(id) + " has no card of its own");
    card_json = boost::json::parse(*trainer.record.card_json);
  }
  r.finish();
  analysis::TrainerCard card;
  try {
    card = trainers::read_trainer_card(card_json);
  } catch (const json::FieldError& e) {
    throw json::FieldError("card." + e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  if (card.flights.size() * seeds.size() > max_flights_flown) {
    throw json::FieldError("seeds", "the card's " + std::to_string(card.flights.size()) + " flights at " +
                                        std::to_string(seeds.size()) + " seeds are more than " +
                                        std::to_string(max_flights_flown) + " flights");
  }
  std::optional<analysis::SixDofNormalFlight> normal;
  if (trainer.sixdof) normal.emplace(*trainer.sixdof);
  const analysis::TrainerContext tc{&trainer.document.parameters, normal ? &*normal : nullptr, {}};
  auto out = trainers::to_json(analysis::run_acceptance(tc, card, seeds));
  out["trainer_id"] = id;
  return json_response(200, out);
}

trainers::TrainerService& generator(Services& s) {
  if (s.trainers == nullptr)
    throw ApiError(503, "unavailable", "Service unavailable", "trainer generation is not available here");
  return *s.trainers;
}

Response generate(Services& s, const RouteContext& ctx) {
  const Id aircraft = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  s.store.read(
      [&](store::Connection& c) { (void)store::require(store::find_aircraft(c, aircraft), "aircraft", aircraft); });
  const Id job =
      generator(s).submit(aircraft, body, ctx.principal ? std::optional<Id>(ctx.principal->token_id) : std::nullopt);
  Response r = json_response(202, boost::json::object{{"job_id", job}, {"state", "queued"}});
  r.with_header("location", "/api/v1/trainer-jobs/" + std::to_string(job));
  return r;
}

Response show_job(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](store::Connection& c) {
    const auto j = store::require(store::find_trainer_job(c, id), "trainer job", id);
    return json_response(
        200, boost::json::object{{"id", j.id},
                                 {"aircraft_id", j.aircraft_id},
                                 {"state", store::name(j.state)},
                                 {"request", boost::json::parse(j.request_json)},
                                 {"simulations", j.simulations_json ? boost::json::parse(*j.simulations_json)
                                                                    : boost::json::value(nullptr)},
                                 {"trainer_id", json::or_null(j.trainer_id)},
                                 {"error", json::or_null(j.error)},
                                 {"created_at", j.created_at},
                                 {"finished_at", json::or_null(j.finished_at)}});
  });
}

}  // namespace

void add_trainer_routes(std::vector<Route>& routes) {
  const auto any = Permission::any_role();
  const auto definers = Permission::only({role_operator, role_admin});
  const auto engineers = Permission::only({role_engineer, role_admin});
  routes.push_back({Method::post, "/api/v1/trainers", definers, default_body_limit,
                    "Store a spin-trainer parameter set (docs/TRAINER.md)", create_trainer});
  routes.push_back({Method::get, "/api/v1/trainers", any, 0, "Spin trainers", list_trainers});
  routes.push_back({Method::get, "/api/v1/trainers/{id}", any, 0,
                    "A trainer: parameters, provenance and card (generated trainers)", show_trainer});
  routes.push_back({Method::post, "/api/v1/trainers/{id}/acceptance", any, default_body_limit,
                    "Fly a trainer card's items for every seed", acceptance});
  routes.push_back({Method::post, "/api/v1/trainers/{id}/cards", definers, default_body_limit,
                    "Keep an acceptance card with its trainer (its items to practise)", add_card});
  routes.push_back({Method::get, "/api/v1/trainers/{id}/cards", any, 0, "A trainer's cards", list_cards});
  routes.push_back({Method::post, "/api/v1/aircraft/{id}/trainer", engineers, default_body_limit,
                    "Generate a trainer from the aircraft's 6-DOF on its data (a job)", generate});
  routes.push_back({Method::get, "/api/v1/trainer-jobs/{id}", any, 0, "A trainer generation job", show_job});
}

}  // namespace rotary::api

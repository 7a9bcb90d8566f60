// 6-DOF simulations: submit (queued for the worker pool), state and metrics, the
// time history, and a spin test card evaluated against it.
#include <boost/json/parse.hpp>

#include <memory>

#include "server/api/handler_support.hpp"
#include "server/api/json_input.hpp"
#include "server/api/services.hpp"
#include "server/json/json_text.hpp"
#include "server/simulations/card_json.hpp"
#include "server/simulations/history_codec.hpp"
#include "server/simulations/metrics_json.hpp"
#include "server/simulations/simulation_request.hpp"
#include "server/simulations/simulation_service.hpp"
#include "server/store/require.hpp"
#include "server/store/simulation_repository.hpp"
#include "server/store/store.hpp"
#include "server/trainers/trainer_flight_request.hpp"

namespace rotary::api {
namespace {

using store::Id;

simulations::SimulationService& service(Services& s) {
  if (s.simulations == nullptr) {
    throw ApiError(503, "unavailable", "Service unavailable", "simulations are not available here");
  }
  return *s.simulations;
}

boost::json::object to_json(const store::SimulationRecord& r, bool with_request) {
  boost::json::object o{{"id", r.id},
                        {"aircraft_id", json::or_null(r.aircraft_id)},
                        {"trainer_id", json::or_null(r.trainer_id)},
                        {"state", store::name(r.state)},
                        {"rows", r.history_rows},
                        {"created_at", r.created_at},
                        {"started_at", json::or_null(r.started_at)},
                        {"finished_at", json::or_null(r.finished_at)},
                        {"error", json::or_null(r.error)}};
  o["metrics"] = r.metrics_json ? boost::json::parse(*r.metrics_json) : boost::json::value(nullptr);
  if (with_request) o["request"] = boost::json::parse(r.request_json);
  return o;
}

Response submit(Services& s, const RouteContext& ctx) {
  auto& sims = service(s);
  const auto body = parse_json_body(ctx.http);
  auto prepared = s.store.read([&](store::Connection& c) { return trainers::prepare_any_simulation(c, body); });
  const std::string text = json::to_json_text(body);
  Id id = 0;
  try {
    id = sims.submit(std::move(prepared), text,
                     ctx.principal ? std::optional<Id>(ctx.principal->token_id) : std::nullopt);
  } catch (const simulations::QueueFull& e) {
    throw ApiError(503, "busy", "Too many simulations waiting", e.what()).with_header("retry-after", "5");
  }
  Response r = json_response(202, boost::json::object{{"id", id}, {"state", "queued"}});
  r.with_header("location", "/api/v1/simulations/" + std::to_string(id));
  return r;
}

Response list_simulations(Services& s, const RouteContext& ctx) {
  std::int64_t limit = 50;
  if (const auto q = ctx.query("limit")) {
    try {
      limit = std::stoll(std::string(*q));
    } catch (const std::exception&) {
      limit = 0;
    }
    if (limit < 1 || limit > 1000) throw json::FieldError("limit", "must be from 1 to 1000");
  }
  return s.store.read([&](store::Connection& c) {
    boost::json::array items;
    for (const auto& r : store::list_simulations(c, limit)) items.push_back(to_json(r, false));
    return json_response(200, boost::json::object{{"simulations", std::move(items)}});
  });
}

Response show_simulation(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](store::Connection& c) {
    return json_response(200, to_json(store::require(store::find_simulation(c, id), "simulation", id), true));
  });
}

// A completed or cancelled simulation has a history (the cancelled one's up to the cancel).
bool has_history(const store::SimulationRecord& r) {
  return r.state == store::SimulationState::completed ||
         (r.state == store::SimulationState::cancelled && r.history_rows > 0);
}

// The simulation's rows; 409 while it has none.
std::vector<simulations::HistoryRow> completed_rows(Services& s, Id id, store::SimulationRecord& rec) {
  std::vector<std::uint8_t> bytes;
  s.store.read([&](store::Connection& c) {
    rec = store::require(store::find_simulation(c, id), "simulation", id);
    if (has_history(rec)) bytes = store::simulation_history(c, id);
  });
  if (!has_history(rec)) {
    const auto state = store::name(rec.state);
    throw conflict(
        "simulation " + std::to_string(id) + " is " + std::string(state) +
            (rec.state == store::SimulationState::cancelled ? " before it ran: it has no history" : ", not completed"),
        {{"state", state}});
  }
  return simulations::unpack_history(bytes, rec.history_rows);
}

Response history(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const std::string format(ctx.query("format").value_or("json"));
  if (format != "json" && format != "csv") throw json::FieldError("format", "must be json or csv");
  store::SimulationRecord rec;
  auto rows = completed_rows(s, id, rec);
  auto tables = rec.metrics_json ? simulations::envelope_tables(boost::json::parse(*rec.metrics_json))
                                 : std::vector<std::string>{};
  auto writer = std::make_shared<simulations::HistoryWriter>(std::move(rows), format == "csv", std::move(tables));
  Response r;
  r.stream = [writer](std::string& out) { return writer->next(out); };
  if (format == "csv") {
    r.content_type = "text/csv; charset=utf-8";
    r.with_header("content-disposition", "attachment; filename=\"simulation-" + std::to_string(id) + ".csv\"");
  }
  return r;
}

Response card(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  const analysis::TestCard test_card = simulations::read_test_card(body);
  store::SimulationRecord rec;
  const auto rows = completed_rows(s, id, rec);
  if (rows.size() < 2) throw conflict("simulation " + std::to_string(id) + " has too short a history to measure");
  std::optional<double> recovery_at;
  const auto request = boost::json::parse(rec.request_json);
  if (const auto* t = request.as_object().if_contains("recovery_at_s"); t && t->is_number()) {
    recovery_at = t->to_number<double>();
  }
  // A trainer flight's recovery input is where its script fired it, kept with its metrics.
  if (rec.metrics_json && rec.trainer_id)
    recovery_at = simulations::trainer_recovery_at(boost::json::parse(*rec.metrics_json));
  const auto metrics = simulations::metrics_of(rows, recovery_at);
  auto out = simulations::to_json(analysis::evaluate_card(test_card, metrics));
  out["simulation_id"] = id;
  return json_response(200, out);
}

Response cancel(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  auto& sims = service(s);
  const auto before = s.store.read(
      [&](store::Connection& c) { return store::require(store::find_simulation(c, id), "simulation", id); });
  using Outcome = simulations::SimulationService::CancelOutcome;
  const Outcome outcome = sims.cancel(id);
  const auto after = s.store.read(
      [&](store::Connection& c) { return store::require(store::find_simulation(c, id), "simulation", id); });
  // Not active, or it completed (or failed) on its own before the cancel reached it.
  if (outcome == Outcome::not_active ||
      (outcome == Outcome::cancelled && after.state != store::SimulationState::cancelled)) {
    const auto state = store::name(outcome == Outcome::not_active ? before.state : after.state);
    throw conflict("simulation " + std::to_string(id) + " is " + std::string(state) +
                       ": only a queued or running one can be cancelled",
                   {{"state", state}});
  }
  // Still stopping after the wait: accepted, the simulation events say when it has.
  return json_response(outcome == Outcome::stopping ? 202 : 200, to_json(after, false));
}

}  // namespace

void add_simulation_routes(std::vector<Route>& routes) {
  const auto any = Permission::any_role();
  const auto eng = Permission::only({role_engineer});
  routes.push_back({Method::post, "/api/v1/simulations", eng, default_body_limit,
                    "Queue a 6-DOF simulation or a trainer flight", submit});
  routes.push_back(
      {Method::get, "/api/v1/simulations", any, 0, "Simulations, newest first (?limit=N)", list_simulations});
  routes.push_back(
      {Method::get, "/api/v1/simulations/{id}", any, 0, "A simulation: state, request, metrics", show_simulation});
  routes.push_back({Method::get, "/api/v1/simulations/{id}/history", any, 0,
                    "A completed simulation's time history (?format=json|csv)", history});
  routes.push_back({Method::post, "/api/v1/simulations/{id}/cancel", eng, 0,
                    "Cancel a queued or running simulation (its history up to the cancel is kept)", cancel});
  routes.push_back({Method::post, "/api/v1/simulations/{id}/card", any, default_body_limit,
                    "Evaluate a spin test card against a completed simulation", card});
}

}  // namespace rotary::api

// Steady-spin predictions of a dataset: the stored live one per mass case, and an
// inline one for a mass case given in the request (stored nowhere).
#include <boost/json/parse.hpp>

#include <map>

#include "analysis/spin_prediction.hpp"
#include "analysis/validation.hpp"
#include "server/api/handler_support.hpp"
#include "server/runs/prediction_json.hpp"
#include "server/runs/prediction_service.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;

Id mass_case_of(Connection& c, const RouteContext& ctx, const store::DatasetRecord& d) {
  const auto cases = store::list_mass_cases(c, d.aircraft_id);
  if (const auto q = ctx.query("mass_case")) {
    Id id = 0;
    try {
      id = std::stoll(std::string(*q));
    } catch (const std::exception&) {
      throw bad_request("mass_case must be a mass case id, not '" + std::string(*q) + "'");
    }
    for (const auto& m : cases) {
      if (m.id == id) return id;
    }
    throw not_found("aircraft " + std::to_string(d.aircraft_id) + " has no mass case " + std::to_string(id));
  }
  if (cases.size() == 1) return cases.front().id;
  throw bad_request("aircraft " + std::to_string(d.aircraft_id) + " has " + std::to_string(cases.size()) +
                    " mass cases: say which with ?mass_case=ID");
}

Response get_prediction(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto lookup = [&] {
    return s.store.read([&](Connection& c) {
      const auto d = store::find_dataset(c, id);
      if (!d) throw not_found("dataset " + std::to_string(id) + " does not exist");
      const Id mc = mass_case_of(c, ctx, *d);
      return std::pair{mc, store::find_prediction(c, id, mc)};
    });
  };
  auto [mass_case, stored] = lookup();
  if (!stored && s.predictions != nullptr) {
    // Not computed yet (a mass case added since the last point): compute it now.
    s.predictions->compute(id);
    stored = lookup().second;
  }
  if (!stored) throw not_found("dataset " + std::to_string(id) + " has no prediction yet");
  auto v = boost::json::parse(stored->result_json).as_object();
  v["dataset_id"] = id;
  v["mass_case_id"] = mass_case;
  v["points_used"] = stored->points_used;
  v["computed_at"] = stored->computed_at;
  return json_response(200, v);
}

Response predict_inline(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  const analysis::MassCase mc = read_mass_case(FieldReader(body, ""));
  const auto in = s.store.read([&](Connection& c) { return runs::prediction_inputs(c, id, mc); });
  if (!in) throw not_found("dataset " + std::to_string(id) + " does not exist");
  auto v = runs::to_json(analysis::predict_spins(*in));
  v["dataset_id"] = id;
  return json_response(200, v);
}

// The modes as one mass-case parameter takes each of the values given: how far the
// cg or the inertias may move before the spin changes.
Response sensitivity(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  FieldReader r(body, "");
  const Id mass_case_id = r.integer("mass_case");
  const std::string parameter = r.string("parameter");
  const auto values = r.number_array("values", 100);
  r.finish();
  const std::map<std::string, double analysis::MassCase::*> parameters{
      {"mass_kg", &analysis::MassCase::mass_kg},
      {"ixx_kg_m2", &analysis::MassCase::ixx_kg_m2},
      {"iyy_kg_m2", &analysis::MassCase::iyy_kg_m2},
      {"izz_kg_m2", &analysis::MassCase::izz_kg_m2},
      {"cg_x_frac_chord", &analysis::MassCase::cg_x_frac_chord},
      {"altitude_m", &analysis::MassCase::altitude_m}};
  const auto member = parameters.find(parameter);
  if (member == parameters.end()) {
    throw invalid_field("parameter", "must be mass_kg, ixx_kg_m2, iyy_kg_m2, izz_kg_m2, cg_x_frac_chord or altitude_m");
  }
  auto base = s.store.read([&](Connection& c) {
    const auto d = store::find_dataset(c, id);
    if (!d) throw not_found("dataset " + std::to_string(id) + " does not exist");
    const auto mc = store::find_mass_case(c, mass_case_id);
    if (!mc || mc->aircraft_id != d->aircraft_id) {
      throw invalid_field("mass_case", "aircraft " + std::to_string(d->aircraft_id) + " has no mass case " +
                                           std::to_string(mass_case_id));
    }
    return runs::prediction_inputs(c, id, mc->mass_case);
  });
  boost::json::array results;
  for (std::size_t i = 0; i < values.size(); ++i) {
    auto in = *base;
    in.mass_case.*(member->second) = values[i];
    if (const auto problem = analysis::check_mass_case(in.mass_case)) {
      throw invalid_field("values[" + std::to_string(i) + "]", parameter + " " + std::to_string(values[i]) +
                                                                   " makes the mass case invalid: " + problem->field + " " + problem->message);
    }
    boost::json::array modes;
    for (const auto& m : analysis::predict_spins(in).modes) modes.push_back(runs::to_json(m));
    results.push_back({{"value", values[i]}, {"modes", std::move(modes)}});
  }
  return json_response(200, boost::json::object{{"dataset_id", id},
                                                {"mass_case_id", mass_case_id},
                                                {"parameter", parameter},
                                                {"results", std::move(results)}});
}

}  // namespace

void add_prediction_routes(std::vector<Route>& routes) {
  const auto any = Permission::any_role();
  routes.push_back({Method::get, "/api/v1/datasets/{id}/prediction", any, 0,
                    "The live steady-spin prediction of a dataset for a mass case", get_prediction});
  routes.push_back({Method::post, "/api/v1/datasets/{id}/predict", any, default_body_limit,
                    "Predict the steady spins of a dataset for a mass case given inline (stored nowhere)",
                    predict_inline});
  routes.push_back({Method::post, "/api/v1/datasets/{id}/sensitivity", any, default_body_limit,
                    "The predicted modes as one mass-case parameter takes each of several values", sensitivity});
}

}  // namespace rotary::api

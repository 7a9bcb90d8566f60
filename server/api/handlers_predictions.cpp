// Steady-spin predictions of a dataset: the live one per mass case, one for a mass
// case given inline (stored nowhere), their sensitivity to a mass-case parameter,
// and the recovery verdict across a configuration's control settings.
#include <algorithm>
#include <vector>

#include "analysis/prediction/recovery.hpp"
#include "analysis/prediction/sensitivity.hpp"
#include "analysis/prediction/spin_prediction.hpp"
#include "server/api/handler_support.hpp"
#include "server/json/json_text.hpp"
#include "server/runs/prediction_json.hpp"
#include "server/runs/prediction_service.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/require.hpp"
#include "server/store/store.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;

runs::PredictionService& prediction_service(Services& s) {
  if (s.predictions == nullptr)
    throw ApiError(503, "unavailable", "Service unavailable", "predictions are not running");
  return *s.predictions;
}

// The mass case of ?mass_case=ID, or the aircraft's only one.
Id mass_case_of(Connection& c, const RouteContext& ctx, const store::DatasetRecord& d) {
  const auto cases = store::list_mass_cases(c, d.aircraft_id);
  if (const auto q = ctx.query("mass_case")) {
    Id id = 0;
    try {
      id = std::stoll(std::string(*q));
    } catch (const std::exception&) {
      throw bad_request("mass_case must be a mass case id, not '" + std::string(*q) + "'");
    }
    if (std::any_of(cases.begin(), cases.end(), [&](const auto& m) { return m.id == id; })) return id;
    throw not_found("aircraft " + std::to_string(d.aircraft_id) + " has no mass case " + std::to_string(id));
  }
  if (cases.size() == 1) return cases.front().id;
  throw bad_request("aircraft " + std::to_string(d.aircraft_id) + " has " + std::to_string(cases.size()) +
                    " mass cases: say which with ?mass_case=ID");
}

Response get_prediction(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  auto& predictions = prediction_service(s);
  const Id mass_case = s.store.read(
      [&](Connection& c) { return mass_case_of(c, ctx, store::require(store::find_dataset(c, id), "dataset", id)); });
  const auto p = predictions.current(id, mass_case);
  if (!p) throw not_found("dataset " + std::to_string(id) + " has no prediction yet");
  return json_response(200, runs::to_json(*p));
}

Response predict_inline(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  const analysis::MassCase mc = json::read_mass_case(json::FieldReader(body, ""));
  const auto in = s.store.read([&](Connection& c) { return runs::prediction_inputs(c, id, mc); });
  if (!in) store::throw_not_found("dataset", id);
  auto v = runs::to_json(analysis::predict_spins(*in));
  v["dataset_id"] = id;
  return json_response(200, v);
}

// The modes as one mass-case parameter takes each of the values given: how far the
// cg or the inertias may move before the spin changes.
Response sensitivity(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  json::FieldReader r(body, "");
  const Id mass_case_id = r.integer("mass_case");
  const std::string parameter = r.string("parameter");
  analysis::SensitivityInputs in;
  in.values = r.number_array("values", 100);
  r.finish();
  const auto which = analysis::mass_parameter_from_name(parameter);
  if (!which) throw json::FieldError("parameter", "must be " + std::string(analysis::mass_parameter_names()));
  in.parameter = *which;
  in.base = s.store.read([&](Connection& c) {
    const auto d = store::require(store::find_dataset(c, id), "dataset", id);
    const auto mc = store::find_mass_case(c, mass_case_id);
    if (!mc || mc->aircraft_id != d.aircraft_id) {
      throw json::FieldError("mass_case", "aircraft " + std::to_string(d.aircraft_id) + " has no mass case " +
                                              std::to_string(mass_case_id));
    }
    return *runs::prediction_inputs(c, id, mc->mass_case);
  });
  std::vector<analysis::SensitivityResult> results;
  try {
    results = analysis::mode_sensitivity(in);
  } catch (const analysis::InvalidSensitivityValue& e) {
    throw json::FieldError("values[" + std::to_string(e.index()) + "]", e.what());
  }
  boost::json::array out;
  for (const auto& res : results) {
    boost::json::array modes;
    for (const auto& m : res.modes) modes.push_back(runs::to_json(m));
    out.push_back({{"value", res.value}, {"modes", std::move(modes)}});
  }
  return json_response(
      200,
      boost::json::object{
          {"dataset_id", id}, {"mass_case_id", mass_case_id}, {"parameter", parameter}, {"results", std::move(out)}});
}

boost::json::object recovery_json(const analysis::DirectionRecovery& d) {
  boost::json::object roles;
  for (const auto& e : d.roles) {
    boost::json::array modes;
    for (const auto& m : e.stable_modes) modes.push_back(runs::to_json(m));
    roles[analysis::control_role_name(e.role)] = {{"dataset_id", e.dataset_id},
                                                  {"controls", json::to_json(e.controls)},
                                                  {"spin", e.spin()},
                                                  {"modes", std::move(modes)}};
  }
  boost::json::array cn_map;
  for (const auto& column : d.recovery_cn_map) {
    boost::json::array points;
    for (const auto& p : column.points) {
      points.push_back(
          {{"omega_b_2v", p.omega_b_2v}, {"Cn", p.cn}, {"effect", p.damping ? "damping" : "autorotative"}});
    }
    cn_map.push_back({{"alpha_deg", column.alpha_deg}, {"beta_deg", column.beta_deg}, {"points", std::move(points)}});
  }
  return {{"direction", analysis::direction_name(d.direction)},
          {"controls", std::move(roles)},
          {"verdict", analysis::verdict_text(d.verdict)},
          {"pro_spin_alpha_deg", json::or_null(d.pro_spin_alpha_deg)},
          {"recovery_cn_map", std::move(cn_map)}};
}

// Across the datasets of one configuration, with the predictions as they stand now.
Response recovery(Services& s, const RouteContext& ctx) {
  const Id config = ctx.id("id");
  auto& predictions = prediction_service(s);
  struct Loaded {
    std::vector<store::DatasetRecord> datasets;
    std::vector<std::vector<analysis::TestPoint>> points;
    Id mass_case = 0;
  };
  const Loaded loaded = s.store.read([&](Connection& c) {
    const auto cfg = store::require(store::find_configuration(c, config), "configuration", config);
    Loaded l;
    for (const auto& d : store::list_datasets(c, cfg.aircraft_id)) {
      if (d.configuration_id != config) continue;
      l.datasets.push_back(d);
      auto& points = l.points.emplace_back();
      store::for_each_point(c, d.id, [&](const store::StoredPoint& p) { points.push_back(p.point); });
    }
    if (l.datasets.empty()) throw not_found("configuration " + std::to_string(config) + " has no datasets");
    l.mass_case = mass_case_of(c, ctx, l.datasets.front());
    return l;
  });
  analysis::RecoveryInputs in;
  for (std::size_t i = 0; i < loaded.datasets.size(); ++i) {
    const auto& d = loaded.datasets[i];
    analysis::RecoveryDataset rd{d.id, d.controls, {}, loaded.points[i]};
    if (const auto p = predictions.current(d.id, loaded.mass_case)) rd.modes = p->prediction.modes;
    in.datasets.push_back(std::move(rd));
  }
  boost::json::array directions;
  for (const auto& d : analysis::assess_recovery(in)) directions.push_back(recovery_json(d));
  return json_response(200, boost::json::object{{"configuration_id", config},
                                                {"mass_case_id", loaded.mass_case},
                                                {"directions", std::move(directions)}});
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
  routes.push_back({Method::get, "/api/v1/configurations/{id}/recovery", any, 0,
                    "Spin or none with pro-spin, neutral and recovery controls, and the recovery verdict", recovery});
}

}  // namespace rotary::api

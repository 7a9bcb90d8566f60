// Steady-spin predictions of a dataset: the stored live one per mass case, and an
// inline one for a mass case given in the request (stored nowhere).
#include <boost/json/parse.hpp>

#include <algorithm>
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
  if (s.predictions != nullptr) {
    if (const auto live = s.predictions->latest(id)) {
      for (const auto& r : live->results) {
        if (r.mass_case_id == mass_case) return json_response(200, runs::to_json(*live, r));
      }
    }
  }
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
  v["source"] = "stored";  // as kept before rotaryd last started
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
                                                                   " makes the mass case invalid: " + problem->field +
                                                                   " " + problem->message);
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

// How a control setting acts on a spin in direction `sign` (+1 right, −1 left): the
// rudder decides, as DESIGN.md reads the GTM tables (recovery controls for a right
// spin are pro-spin for a left one): with the spin (δr < 0 for a right spin) is
// pro-spin, against it recovery; all at zero is neutral.
std::string control_role(const analysis::ControlSetting& c, double sign) {
  if (c.de_deg == 0.0 && c.da_deg == 0.0 && c.dr_deg == 0.0) return "neutral";
  const double rudder_with_spin = -sign * c.dr_deg;
  if (rudder_with_spin > 0.0) return "pro_spin";
  if (rudder_with_spin < 0.0) return "recovery";
  return "other";
}

boost::json::object prediction_of(Services& s, Id dataset, Id mass_case) {
  auto stored = s.store.read([&](Connection& c) { return store::find_prediction(c, dataset, mass_case); });
  if (!stored && s.predictions != nullptr) {
    s.predictions->compute(dataset);
    stored = s.store.read([&](Connection& c) { return store::find_prediction(c, dataset, mass_case); });
  }
  if (!stored) return {};
  return boost::json::parse(stored->result_json).as_object();
}

// Across the datasets of one configuration: is a spin predicted with pro-spin,
// neutral and recovery controls, the paper's verdict, and below the pro-spin mode's
// α the yawing moment with recovery controls against Ω̄ (damping or autorotative).
Response recovery(Services& s, const RouteContext& ctx) {
  const Id config = ctx.id("id");
  const auto [datasets, mass_case] = s.store.read([&](Connection& c) {
    const auto cfg = store::find_configuration(c, config);
    if (!cfg) throw not_found("configuration " + std::to_string(config) + " does not exist");
    std::vector<store::DatasetRecord> ds;
    for (const auto& d : store::list_datasets(c, cfg->aircraft_id)) {
      if (d.configuration_id == config) ds.push_back(d);
    }
    if (ds.empty()) throw not_found("configuration " + std::to_string(config) + " has no datasets");
    return std::pair{ds, mass_case_of(c, ctx, ds.front())};
  });
  boost::json::array directions;
  for (const double sign : {1.0, -1.0}) {
    const char* name = sign > 0 ? "right" : "left";
    boost::json::object by_role;
    std::optional<double> pro_spin_alpha;
    const store::DatasetRecord* recovery_dataset = nullptr;
    for (const auto& d : datasets) {
      const std::string role = control_role(d.controls, sign);
      if (role == "other") continue;
      const auto pred = prediction_of(s, d.id, mass_case);
      boost::json::array modes;
      if (!pred.empty()) {
        for (const auto& m : pred.at("modes").as_array()) {
          if (m.at("direction").as_string() == name && m.at("stable").as_bool()) modes.push_back(m);
        }
      }
      if (role == "pro_spin" && !modes.empty()) pro_spin_alpha = modes.front().at("alpha_deg").as_double();
      if (role == "recovery") recovery_dataset = &d;
      boost::json::object entry{{"dataset_id", d.id},
                                {"controls", to_json(d.controls)},
                                {"spin", !modes.empty()},
                                {"modes", std::move(modes)}};
      by_role[role] = std::move(entry);  // one dataset per role: the last of several wins
    }
    const auto spins = [&](const char* role) -> std::optional<bool> {
      const auto* e = by_role.if_contains(role);
      if (!e) return std::nullopt;
      return e->at("spin").as_bool();
    };
    std::string verdict;
    const auto pro = spins("pro_spin");
    const auto rec = spins("recovery");
    const auto neu = spins("neutral");
    if (!pro || !rec) {
      verdict = "insufficient data";  // pro-spin and recovery datasets are both needed
    } else if (!*pro) {
      verdict = "no spin";
    } else if (*rec) {
      verdict = "not recoverable";
    } else {
      verdict = (neu && *neu) ? "recoverable with recovery controls" : "recoverable";
    }
    // Below the spin α with recovery controls: Cn against Ω̄ in the spin's sense, at
    // the β nearest zero. Negative (in the spin's sense) opposes the rotation.
    boost::json::array cn_map;
    if (recovery_dataset && pro_spin_alpha) {
      const auto points = s.store.read([&](Connection& c) { return store::list_points(c, recovery_dataset->id); });
      std::map<double, std::map<double, std::vector<std::pair<double, double>>>> grid;  // α → β → (Ω̄, Cn)
      for (const auto& p : points) {
        if (p.point.alpha_deg <= *pro_spin_alpha && p.point.omega_b_2v * sign > 0.0) {
          grid[p.point.alpha_deg][p.point.beta_deg].emplace_back(p.point.omega_b_2v, p.point.coefficients.cn);
        }
      }
      for (auto& [alpha, betas] : grid) {
        auto& [beta, column] = *std::min_element(betas.begin(), betas.end(), [](const auto& a, const auto& b) {
          return std::abs(a.first) < std::abs(b.first);
        });
        std::sort(column.begin(), column.end());
        boost::json::array entries;
        for (const auto& [w, cn] : column) {
          entries.push_back({{"omega_b_2v", w}, {"Cn", cn}, {"effect", cn * sign < 0.0 ? "damping" : "autorotative"}});
        }
        cn_map.push_back({{"alpha_deg", alpha}, {"beta_deg", beta}, {"points", std::move(entries)}});
      }
    }
    directions.push_back({{"direction", name},
                          {"controls", std::move(by_role)},
                          {"verdict", verdict},
                          {"pro_spin_alpha_deg", pro_spin_alpha ? boost::json::value(*pro_spin_alpha) : nullptr},
                          {"recovery_cn_map", std::move(cn_map)}});
  }
  return json_response(
      200, boost::json::object{
               {"configuration_id", config}, {"mass_case_id", mass_case}, {"directions", std::move(directions)}});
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

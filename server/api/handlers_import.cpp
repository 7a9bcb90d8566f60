// Coefficient-table import: all or nothing, rows grouped into datasets by
// (configuration, control setting).
#include <map>

#include "analysis/aircraft/coefficient_table.hpp"
#include "server/api/handler_support.hpp"
#include "server/api/idempotency.hpp"
#include "server/runs/prediction_service.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;

struct Group {
  std::string config;
  analysis::ControlSetting controls;
  std::vector<store::NewPoint> points;
};

ApiError table_problem(const analysis::TableError& e) {
  boost::json::object extra{{"line", e.line()}};
  if (e.column() > 0) extra["column"] = e.column();
  if (!e.field().empty()) extra["field"] = e.field();
  if (e.kind() == analysis::TableError::Kind::syntax)
    return bad_request(std::string("malformed CSV: ") + e.what(), extra);
  return unprocessable(std::string("bad value in CSV: ") + e.what(), extra);
}

std::vector<Group> group_rows(const analysis::CoefficientTable& table, const std::string& default_config) {
  std::vector<Group> groups;
  std::map<std::pair<std::string, analysis::ControlSetting>, std::size_t> index;
  for (const auto& row : table.rows) {
    const std::string& config = row.config.empty() ? default_config : row.config;
    const auto key = std::pair{config, row.point.controls};
    auto [it, inserted] = index.emplace(key, groups.size());
    if (inserted) groups.push_back({config, row.point.controls, {}});
    groups[it->second].points.push_back(
        {&row.point, "line " + std::to_string(row.line), std::nullopt, std::nullopt, 0});
  }
  return groups;
}

Response import_table(Services& s, const RouteContext& ctx) {
  const Id aircraft_id = ctx.id("id");
  require_content_type(ctx.http, "text/csv");
  const std::string config_param(ctx.query("config").value_or(""));
  const std::string label(ctx.query("label").value_or(""));
  if (config_param.size() > 100) throw json::FieldError("config", "is longer than 100 characters");

  analysis::CoefficientTable table;
  try {
    table = analysis::parse_coefficient_table(ctx.http.body);
  } catch (const analysis::TableError& e) {
    throw table_problem(e);
  }
  if (config_param.empty()) {
    for (const auto& row : table.rows) {
      if (row.config.empty()) {
        throw json::FieldError("config",
                               "give ?config=NAME or a config column (line " + std::to_string(row.line) + " has none)");
      }
    }
  }
  const std::vector<Group> groups = group_rows(table, config_param);

  struct Outcome {
    Id import_id = 0;
    Id first_configuration = 0;
    boost::json::array configurations;
    boost::json::array datasets;
    std::optional<Response> answer;  // replayed, or to give
  };
  const Idempotency idempotency(ctx);
  Outcome out = s.store.write([&](Connection& c) {
    Outcome o;
    if ((o.answer = idempotency.replay(c))) return o;
    store::require(store::find_aircraft(c, aircraft_id), "aircraft", aircraft_id);
    const Id import_id =
        store::insert_import(c, aircraft_id, label, static_cast<std::int64_t>(table.rows.size()),
                             ctx.principal ? std::optional<Id>(ctx.principal->token_id) : std::nullopt);
    o.import_id = import_id;
    std::map<std::string, Id> config_ids;
    for (const auto& g : groups) {
      auto it = config_ids.find(g.config);
      if (it == config_ids.end()) {
        const auto existing = store::find_configuration_by_name(c, aircraft_id, g.config);
        const Id id = existing ? existing->id
                               : store::insert_configuration(c, aircraft_id, g.config, components_from_name(g.config));
        it = config_ids.emplace(g.config, id).first;
        o.configurations.push_back({{"id", id}, {"name", g.config}, {"created", !existing}});
      }
      const Id dataset_id = store::find_or_create_dataset(c, it->second, g.controls, "import");
      std::vector<store::NewPoint> points = g.points;
      for (auto& p : points) {
        p.source = "import " + std::to_string(import_id) + ", " + p.source;
        p.import_id = import_id;
      }
      store::insert_points(c, dataset_id, points);
      o.datasets.push_back({{"id", dataset_id},
                            {"configuration_id", it->second},
                            {"controls", json::to_json(g.controls)},
                            {"points", g.points.size()}});
    }
    o.first_configuration = config_ids.at(groups.front().config);
    store::append_audit(c, audit_entry(ctx, "dataset.import", "aircraft/" + std::to_string(aircraft_id),
                                       {{"rows", table.rows.size()}, {"datasets", o.datasets}}));
    o.answer = created({{"import_id", o.import_id},
                        {"configuration_id", o.first_configuration},
                        {"configurations", o.configurations},
                        {"datasets", o.datasets},
                        {"rows", table.rows.size()}},
                       "/api/v1/datasets/" + std::to_string(o.datasets.at(0).as_object().at("id").as_int64()));
    idempotency.remember(c, *o.answer);
    return o;
  });
  if (s.predictions != nullptr) {
    for (const auto& d : out.datasets) s.predictions->dataset_changed(d.as_object().at("id").as_int64());
  }
  return std::move(*out.answer);
}

}  // namespace

void add_import_routes(std::vector<Route>& routes) {
  routes.push_back({Method::post, "/api/v1/aircraft/{id}/import", Permission::only({role_operator}), import_body_limit,
                    "Import a coefficient-table CSV", import_table});
}

}  // namespace rotary::api

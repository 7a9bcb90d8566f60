// Datasets and their points, as JSON or as the coefficient-table CSV.
#include <charconv>

#include "analysis/coefficient_table.hpp"
#include "server/api/handler_support.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;

std::optional<Id> optional_id_query(const RouteContext& ctx, std::string_view name) {
  const auto v = ctx.query(name);
  if (!v) return std::nullopt;
  Id id = 0;
  const auto res = std::from_chars(v->data(), v->data() + v->size(), id);
  if (res.ec != std::errc{} || res.ptr != v->data() + v->size() || id <= 0) {
    throw invalid_field(std::string(name), "must be a positive integer id");
  }
  return id;
}

Response list_datasets(Services& s, const RouteContext& ctx) {
  const auto aircraft = optional_id_query(ctx, "aircraft");
  return s.store.read([&](Connection& c) {
    boost::json::array items;
    for (const auto& d : store::list_datasets(c, aircraft)) items.push_back(to_json(d));
    return json_response(200, boost::json::object{{"datasets", std::move(items)}});
  });
}

store::DatasetRecord require_dataset(Connection& c, Id id) {
  auto d = store::find_dataset(c, id);
  if (!d) throw not_found("dataset " + std::to_string(id) + " does not exist");
  return *d;
}

Response get_dataset(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](Connection& c) { return json_response(200, to_json(require_dataset(c, id))); });
}

Response get_points(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const std::string format(ctx.query("format").value_or("json"));
  if (format != "json" && format != "csv") throw invalid_field("format", "must be json or csv");
  return s.store.read([&](Connection& c) {
    const auto d = require_dataset(c, id);
    Response r;
    if (format == "csv") {
      const bool with_u = store::dataset_has_uncertainty(c, id);
      r.content_type = "text/csv; charset=utf-8";
      r.body.reserve(static_cast<std::size_t>(d.point_count) * 160 + 256);
      r.body += "# dataset " + std::to_string(d.id) + ", configuration " + d.configuration_name +
                ", exported by rotaryd; body axes about the MRC\n";
      analysis::append_table_header(r.body, with_u);
      store::for_each_point(c, id, [&](const store::StoredPoint& p) {
        analysis::append_table_row(r.body, d.configuration_name, p.point, with_u);
      });
      r.with_header("content-disposition", "attachment; filename=\"dataset-" + std::to_string(id) + ".csv\"");
      return r;
    }
    boost::json::array points;
    points.reserve(static_cast<std::size_t>(d.point_count));
    store::for_each_point(c, id, [&](const store::StoredPoint& p) { points.push_back(to_json(p)); });
    return json_response(200, boost::json::object{{"dataset", to_json(d)}, {"points", std::move(points)}});
  });
}

}  // namespace

void add_dataset_routes(std::vector<Route>& routes) {
  const auto any = Permission::any_role();
  routes.push_back({Method::get, "/api/v1/datasets", any, 0, "List datasets (optionally ?aircraft=ID)", list_datasets});
  routes.push_back({Method::get, "/api/v1/datasets/{id}", any, 0, "A dataset", get_dataset});
  routes.push_back(
      {Method::get, "/api/v1/datasets/{id}/points", any, 0, "A dataset's points (?format=json|csv)", get_points});
}

}  // namespace rotary::api

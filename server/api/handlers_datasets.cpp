// Datasets (their points are exported by handlers_exports.cpp).
#include <charconv>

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
    throw json::FieldError(std::string(name), "must be a positive integer id");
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

Response get_dataset(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](Connection& c) {
    return json_response(200, to_json(store::require(store::find_dataset(c, id), "dataset", id)));
  });
}

}  // namespace

void add_dataset_routes(std::vector<Route>& routes) {
  const auto any = Permission::any_role();
  routes.push_back({Method::get, "/api/v1/datasets", any, 0, "List datasets (optionally ?aircraft=ID)", list_datasets});
  routes.push_back({Method::get, "/api/v1/datasets/{id}", any, 0, "A dataset", get_dataset});
}

}  // namespace rotary::api

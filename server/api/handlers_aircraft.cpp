// Aircraft, mass cases and configurations.
#include "server/api/handler_support.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;

void require_aircraft(Connection& c, Id id) {
  if (!store::find_aircraft(c, id)) throw not_found("aircraft " + std::to_string(id) + " does not exist");
}

Response create_aircraft(Services& s, const RouteContext& ctx) {
  const AircraftInput in = read_aircraft(parse_json_body(ctx.http));
  const auto [id, mass_case_ids] = s.store.write([&](Connection& c) {
    const Id aircraft_id = store::insert_aircraft(c, in.name, in.reference);
    boost::json::array mc_ids;
    for (const auto& mc : in.mass_cases) mc_ids.emplace_back(store::insert_mass_case(c, aircraft_id, mc));
    store::append_audit(c, audit_entry(ctx, "aircraft.create", "aircraft/" + std::to_string(aircraft_id),
                                       {{"name", in.name}, {"mass_cases", mc_ids}}));
    return std::pair{aircraft_id, mc_ids};
  });
  return created({{"id", id}, {"mass_case_ids", mass_case_ids}}, "/api/v1/aircraft/" + std::to_string(id));
}

Response list_aircraft(Services& s, const RouteContext&) {
  return s.store.read([](Connection& c) {
    boost::json::array items;
    for (const auto& a : store::list_aircraft(c)) items.push_back(to_json(a));
    return json_response(200, boost::json::object{{"aircraft", std::move(items)}});
  });
}

Response get_aircraft(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](Connection& c) {
    const auto a = store::find_aircraft(c, id);
    if (!a) throw not_found("aircraft " + std::to_string(id) + " does not exist");
    boost::json::object o = to_json(*a);
    boost::json::array mcs;
    for (const auto& m : store::list_mass_cases(c, id)) mcs.push_back(to_json(m));
    boost::json::array cfgs;
    for (const auto& cfg : store::list_configurations(c, id)) cfgs.push_back(to_json(cfg));
    boost::json::array imports;
    for (const auto& i : store::list_imports(c, id)) {
      imports.push_back({{"id", i.id}, {"label", i.label}, {"rows", i.rows}, {"created_at", i.created_at}});
    }
    o["mass_cases"] = std::move(mcs);
    o["configurations"] = std::move(cfgs);
    o["imports"] = std::move(imports);
    return json_response(200, o);
  });
}

Response create_mass_case(Services& s, const RouteContext& ctx) {
  const Id aircraft_id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  const analysis::MassCase mc = read_mass_case(FieldReader(body, ""));
  const Id id = s.store.write([&](Connection& c) {
    require_aircraft(c, aircraft_id);
    const Id mc_id = store::insert_mass_case(c, aircraft_id, mc);
    store::append_audit(c, audit_entry(ctx, "mass_case.create", "mass-cases/" + std::to_string(mc_id),
                                       {{"aircraft_id", aircraft_id}, {"name", mc.name}}));
    return mc_id;
  });
  return created({{"id", id}}, "/api/v1/mass-cases/" + std::to_string(id));
}

Response get_mass_case(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto mc = s.store.read([&](Connection& c) { return store::find_mass_case(c, id); });
  if (!mc) throw not_found("mass case " + std::to_string(id) + " does not exist");
  return json_response(200, to_json(*mc));
}

Response put_mass_case(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  const analysis::MassCase mc = read_mass_case(FieldReader(body, ""));
  const auto stored = s.store.write([&](Connection& c) {
    if (!store::update_mass_case(c, id, mc)) throw not_found("mass case " + std::to_string(id) + " does not exist");
    store::append_audit(c,
                        audit_entry(ctx, "mass_case.update", "mass-cases/" + std::to_string(id), {{"name", mc.name}}));
    return *store::find_mass_case(c, id);
  });
  return json_response(200, to_json(stored));
}

Response delete_mass_case(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  s.store.write([&](Connection& c) {
    if (!store::delete_mass_case(c, id)) throw not_found("mass case " + std::to_string(id) + " does not exist");
    store::append_audit(c, audit_entry(ctx, "mass_case.delete", "mass-cases/" + std::to_string(id)));
  });
  return no_content();
}

Response create_configuration(Services& s, const RouteContext& ctx) {
  const Id aircraft_id = ctx.id("id");
  const ConfigurationInput in = read_configuration(parse_json_body(ctx.http));
  const Id id = s.store.write([&](Connection& c) {
    require_aircraft(c, aircraft_id);
    if (const auto existing = store::find_configuration_by_name(c, aircraft_id, in.name)) {
      throw conflict("aircraft " + std::to_string(aircraft_id) + " already has a configuration named '" + in.name + "'",
                     {{"id", existing->id}});
    }
    const Id cfg_id = store::insert_configuration(c, aircraft_id, in.name, in.components);
    store::append_audit(c, audit_entry(ctx, "configuration.create", "configurations/" + std::to_string(cfg_id),
                                       {{"aircraft_id", aircraft_id}, {"name", in.name}}));
    return cfg_id;
  });
  return created({{"id", id}}, "/api/v1/configurations/" + std::to_string(id));
}

Response get_configuration(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](Connection& c) {
    const auto cfg = store::find_configuration(c, id);
    if (!cfg) throw not_found("configuration " + std::to_string(id) + " does not exist");
    boost::json::object o = to_json(*cfg);
    boost::json::array datasets;
    for (const auto& d : store::list_datasets(c, cfg->aircraft_id)) {
      if (d.configuration_id == id) datasets.push_back(to_json(d));
    }
    o["datasets"] = std::move(datasets);
    return json_response(200, o);
  });
}

}  // namespace

void add_aircraft_routes(std::vector<Route>& routes) {
  const auto ops = Permission::only({role_operator});
  const auto eng = Permission::only({role_engineer});
  const auto any = Permission::any_role();
  routes.push_back({Method::post, "/api/v1/aircraft", ops, default_body_limit, "Define an aircraft", create_aircraft});
  routes.push_back({Method::get, "/api/v1/aircraft", any, 0, "List aircraft", list_aircraft});
  routes.push_back({Method::get, "/api/v1/aircraft/{id}", any, 0, "An aircraft with its mass cases and configurations",
                    get_aircraft});
  routes.push_back(
      {Method::post, "/api/v1/aircraft/{id}/mass-cases", eng, default_body_limit, "Add a mass case", create_mass_case});
  routes.push_back({Method::get, "/api/v1/mass-cases/{id}", any, 0, "A mass case", get_mass_case});
  routes.push_back(
      {Method::put, "/api/v1/mass-cases/{id}", eng, default_body_limit, "Replace a mass case", put_mass_case});
  routes.push_back({Method::delete_, "/api/v1/mass-cases/{id}", eng, 0, "Delete a mass case", delete_mass_case});
  routes.push_back({Method::post, "/api/v1/aircraft/{id}/configurations", ops, default_body_limit,
                    "Add a configuration (component build-up state)", create_configuration});
  routes.push_back(
      {Method::get, "/api/v1/configurations/{id}", any, 0, "A configuration with its datasets", get_configuration});
}

}  // namespace rotary::api

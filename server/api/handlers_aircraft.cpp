// Aircraft, mass cases and configurations.
#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include "acquisition/run_spec.hpp"
#include "server/api/handler_support.hpp"
#include "server/runs/run_json.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;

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
    boost::json::object o = to_json(store::require(store::find_aircraft(c, id), "aircraft", id));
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
  const analysis::MassCase mc = json::read_mass_case(json::FieldReader(body, ""));
  const Id id = s.store.write([&](Connection& c) {
    store::require(store::find_aircraft(c, aircraft_id), "aircraft", aircraft_id);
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
  return json_response(200, to_json(store::require(mc, "mass case", id)));
}

Response put_mass_case(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  const analysis::MassCase mc = json::read_mass_case(json::FieldReader(body, ""));
  const auto stored = s.store.write([&](Connection& c) {
    store::require(store::update_mass_case(c, id, mc), "mass case", id);
    store::append_audit(c,
                        audit_entry(ctx, "mass_case.update", "mass-cases/" + std::to_string(id), {{"name", mc.name}}));
    return *store::find_mass_case(c, id);
  });
  return json_response(200, to_json(stored));
}

Response delete_mass_case(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  s.store.write([&](Connection& c) {
    store::require(store::delete_mass_case(c, id), "mass case", id);
    store::append_audit(c, audit_entry(ctx, "mass_case.delete", "mass-cases/" + std::to_string(id)));
  });
  return no_content();
}

double positive(json::FieldReader& r, std::string_view key, double fallback) {
  if (!r.has(key)) return fallback;
  const double v = r.number(key);
  if (v <= 0.0) throw json::FieldError(r.path_of(key), "must be positive");
  return v;
}

acquisition::Vector3 position(json::FieldReader& r, std::string_view key, const acquisition::Vector3& fallback) {
  const auto* v = r.optional_value(key);
  if (v == nullptr) return fallback;
  const auto p = r.number_array(key, 3);
  if (p.size() != 3) throw json::FieldError(r.path_of(key), "must be [x, y, z] in metres");
  const acquisition::Vector3 out(p[0], p[1], p[2]);
  if (out.norm() > 10.0) throw json::FieldError(r.path_of(key), "is more than 10 m from the MRC");
  return out;
}

// Model-scale geometry: each member given replaces the default for the aircraft.
acquisition::ModelGeometry read_model(json::FieldReader r, const analysis::ReferenceGeometry& aircraft) {
  acquisition::ModelGeometry g = acquisition::default_model_geometry(aircraft);
  g.span_m = positive(r, "span_m", g.span_m);
  g.area_m2 = positive(r, "area_m2", g.area_m2);
  g.chord_m = positive(r, "chord_m", g.chord_m);
  if (r.has("mrc_x_frac_chord")) g.mrc_x_frac_chord = r.number("mrc_x_frac_chord");
  g.balance_centre_m = position(r, "balance_centre_m", g.balance_centre_m);
  g.mass_kg = positive(r, "mass_kg", g.mass_kg);
  g.cg_m = position(r, "cg_m", g.cg_m);
  if (r.has("inertia_kg_m2")) {
    json::FieldReader i = r.object("inertia_kg_m2");
    g.inertia_kg_m2(0, 0) = positive(i, "ixx", g.inertia_kg_m2(0, 0));
    g.inertia_kg_m2(1, 1) = positive(i, "iyy", g.inertia_kg_m2(1, 1));
    g.inertia_kg_m2(2, 2) = positive(i, "izz", g.inertia_kg_m2(2, 2));
    if (i.has("ixz")) g.inertia_kg_m2(0, 2) = g.inertia_kg_m2(2, 0) = -i.number("ixz");
    i.finish();
    const double ixx = g.inertia_kg_m2(0, 0), iyy = g.inertia_kg_m2(1, 1), izz = g.inertia_kg_m2(2, 2);
    if (ixx + iyy < izz || iyy + izz < ixx || ixx + izz < iyy) {
      throw json::FieldError("model.inertia_kg_m2", "violates the triangle inequality of a rigid body");
    }
  }
  r.finish();
  return g;
}

Response create_configuration(Services& s, const RouteContext& ctx) {
  const Id aircraft_id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  const boost::json::value* model = body.is_object() ? body.as_object().if_contains("model") : nullptr;
  boost::json::value rest = body;
  if (model) rest.as_object().erase("model");
  const ConfigurationInput in = read_configuration(rest);
  const Id id = s.store.write([&](Connection& c) {
    const auto aircraft = store::require(store::find_aircraft(c, aircraft_id), "aircraft", aircraft_id);
    std::optional<std::string> model_json;
    if (model) {
      const boost::json::value wrapped{{"model", *model}};
      json::FieldReader top(wrapped, "");
      model_json = boost::json::serialize(acquisition::to_json(read_model(top.object("model"), aircraft.reference)));
    }
    if (const auto existing = store::find_configuration_by_name(c, aircraft_id, in.name)) {
      throw conflict("aircraft " + std::to_string(aircraft_id) + " already has a configuration named '" + in.name + "'",
                     {{"id", existing->id}});
    }
    const Id cfg_id = store::insert_configuration(c, aircraft_id, in.name, in.components, model_json);
    store::append_audit(c, audit_entry(ctx, "configuration.create", "configurations/" + std::to_string(cfg_id),
                                       {{"aircraft_id", aircraft_id}, {"name", in.name}}));
    return cfg_id;
  });
  return created({{"id", id}}, "/api/v1/configurations/" + std::to_string(id));
}

Response get_configuration(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](Connection& c) {
    const auto cfg = store::require(store::find_configuration(c, id), "configuration", id);
    boost::json::object o = to_json(cfg);
    const auto aircraft = store::find_aircraft(c, cfg.aircraft_id);
    o["model"] = acquisition::to_json(runs::model_geometry_of(cfg.model_json, aircraft->reference));
    o["model_is_default"] = !cfg.model_json.has_value();
    boost::json::array datasets;
    for (const auto& d : store::list_datasets(c, cfg.aircraft_id)) {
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

// Forced-oscillation tables: imported as CSV (the form of GTM's
// osc_*_rate_increment.csv, see analysis/oscillation_table.hpp), checked in full
// before anything is stored, then named in a simulation's "aero" to add dynamic
// derivatives to aerodynamics built from stored datasets.
#include "analysis/aero/oscillation_table.hpp"
#include "analysis/text/csv_reader.hpp"
#include "server/api/handler_support.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/oscillation_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;

const char* default_name(analysis::FlowVariable rate) {
  switch (rate) {
    case analysis::FlowVariable::p_hat:
      return "roll";
    case analysis::FlowVariable::q_hat:
      return "pitch";
    default:
      return "yaw";
  }
}

boost::json::object to_json(const store::OscillationTableRecord& r) {
  boost::json::array outputs;
  std::string_view rest = r.outputs;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    outputs.emplace_back(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  return {{"id", r.id},
          {"aircraft_id", r.aircraft_id},
          {"name", r.name},
          {"rate", r.rate},
          {"outputs", std::move(outputs)},
          {"alpha_count", r.alpha_count},
          {"rate_count", r.rate_count},
          {"created_at", r.created_at}};
}

analysis::OscillationTable parse_table(const std::string& csv) {
  try {
    return analysis::parse_oscillation_table(csv, "oscillation table");
  } catch (const analysis::CsvSyntaxError& e) {
    throw bad_request(std::string("malformed CSV: ") + e.what(), {{"line", e.line()}, {"column", e.column()}});
  } catch (const analysis::GridError& e) {
    boost::json::object extra;
    if (e.line() > 0) extra["line"] = e.line();
    if (e.column() > 0) extra["column"] = e.column();
    throw unprocessable(std::string("bad forced-oscillation table: ") + e.what(), std::move(extra));
  }
}

Response import(Services& s, const RouteContext& ctx) {
  const Id aircraft_id = ctx.id("id");
  require_content_type(ctx.http, "text/csv");
  const analysis::OscillationTable table = parse_table(ctx.http.body);
  store::OscillationTableRecord rec;
  rec.aircraft_id = aircraft_id;
  rec.name = std::string(ctx.query("name").value_or(default_name(table.rate)));
  if (rec.name.empty() || rec.name.size() > 100) throw json::FieldError("name", "must be 1 to 100 characters");
  rec.rate = table.rate_name;
  for (const auto& o : table.output_names) rec.outputs += (rec.outputs.empty() ? "" : ",") + o;
  rec.alpha_count = static_cast<std::int64_t>(table.term.table.axis(0).size());
  rec.rate_count = static_cast<std::int64_t>(table.term.table.axis(1).size());
  if (ctx.principal) rec.token_id = ctx.principal->token_id;
  const Id id = s.store.write([&](Connection& c) {
    store::require(store::find_aircraft(c, aircraft_id), "aircraft", aircraft_id);
    if (const auto existing = store::find_oscillation_table_by_name(c, aircraft_id, rec.name)) {
      throw conflict("aircraft " + std::to_string(aircraft_id) + " already has an oscillation table named '" +
                         rec.name + "' (give ?name=)",
                     {{"id", existing->id}});
    }
    const Id table_id = store::insert_oscillation_table(c, rec, ctx.http.body);
    store::append_audit(c,
                        audit_entry(ctx, "oscillation_table.import", "oscillation-tables/" + std::to_string(table_id),
                                    {{"aircraft_id", aircraft_id}, {"name", rec.name}, {"rate", rec.rate}}));
    return table_id;
  });
  return created(s.store.read([&](Connection& c) { return to_json(*store::find_oscillation_table(c, id)); }),
                 "/api/v1/oscillation-tables/" + std::to_string(id));
}

Response list_tables(Services& s, const RouteContext& ctx) {
  const Id aircraft_id = ctx.id("id");
  return s.store.read([&](Connection& c) {
    store::require(store::find_aircraft(c, aircraft_id), "aircraft", aircraft_id);
    boost::json::array items;
    for (const auto& t : store::list_oscillation_tables(c, aircraft_id)) items.push_back(to_json(t));
    return json_response(200, boost::json::object{{"oscillation_tables", std::move(items)}});
  });
}

Response show_table(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const std::string format(ctx.query("format").value_or("json"));
  if (format != "json" && format != "csv") throw json::FieldError("format", "must be json or csv");
  return s.store.read([&](Connection& c) {
    const auto rec = store::require(store::find_oscillation_table(c, id), "oscillation table", id);
    if (format == "json") return json_response(200, to_json(rec));
    Response r;
    r.content_type = "text/csv; charset=utf-8";
    r.body = store::oscillation_table_csv(c, id).value_or("");
    return r;
  });
}

}  // namespace

void add_oscillation_routes(std::vector<Route>& routes) {
  const auto any = Permission::any_role();
  const auto writers = Permission::only({role_operator, role_engineer});
  routes.push_back({Method::post, "/api/v1/aircraft/{id}/oscillation-tables", writers, import_body_limit,
                    "Import a forced-oscillation table CSV (?name=)", import});
  routes.push_back({Method::get, "/api/v1/aircraft/{id}/oscillation-tables", any, 0,
                    "An aircraft's forced-oscillation tables", list_tables});
  routes.push_back({Method::get, "/api/v1/oscillation-tables/{id}", any, 0,
                    "A forced-oscillation table (?format=json|csv)", show_table});
}

}  // namespace rotary::api

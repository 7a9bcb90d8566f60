// Batch exports that may be larger than is sensible to build in memory: streamed in
// pieces from a reader connection of their own.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>

#include "analysis/number_text.hpp"
#include "server/api/buildup_export.hpp"
#include "server/api/handler_support.hpp"
#include "server/api/services.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/store.hpp"

namespace rotary::api {
namespace {

using store::Id;

std::optional<double> control_query(const RouteContext& ctx, std::string_view name) {
  const auto v = ctx.query(name);
  if (!v) return std::nullopt;
  const auto d = analysis::parse_double(*v);
  if (!d || !std::isfinite(*d) || std::abs(*d) > 90.0) {
    throw invalid_field(std::string(name), "must be a deflection in degrees within ±90, not '" + std::string(*v) + "'");
  }
  return d;
}

std::vector<Id> configurations_query(const RouteContext& ctx) {
  std::vector<Id> ids;
  const auto v = ctx.query("configurations");
  if (!v) return ids;
  std::string_view rest = *v;
  for (std::size_t i = 0; !rest.empty() || i == 0; ++i) {
    const auto comma = rest.find(',');
    const auto item = rest.substr(0, comma);
    Id id = 0;
    const auto res = std::from_chars(item.data(), item.data() + item.size(), id);
    if (res.ec != std::errc{} || res.ptr != item.data() + item.size() || id <= 0) {
      throw invalid_field("configurations[" + std::to_string(i) + "]",
                          "must be a configuration id, not '" + std::string(item) + "'");
    }
    ids.push_back(id);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return ids;
}

Response get_buildup(Services& s, const RouteContext& ctx) {
  const Id aircraft_id = ctx.id("id");
  const std::string format(ctx.query("format").value_or("csv"));
  if (format != "json" && format != "csv") throw invalid_field("format", "must be csv or json");
  store::BuildupFilter filter;
  filter.aircraft_id = aircraft_id;
  filter.de_deg = control_query(ctx, "de_deg");
  filter.da_deg = control_query(ctx, "da_deg");
  filter.dr_deg = control_query(ctx, "dr_deg");
  filter.configurations = configurations_query(ctx);

  auto conn = s.store.open_reader();
  // One snapshot for the header and every condition after it.
  conn->exec("BEGIN");
  BuildupExportSetup setup;
  setup.format = format == "csv" ? ExportFormat::csv : ExportFormat::json;
  const auto aircraft = store::find_aircraft(*conn, aircraft_id);
  if (!aircraft) throw not_found("aircraft " + std::to_string(aircraft_id) + " does not exist");
  setup.aircraft = *aircraft;
  const auto all = store::list_configurations(*conn, aircraft_id);
  if (filter.configurations.empty()) {
    setup.configurations = all;
  } else {
    for (std::size_t i = 0; i < filter.configurations.size(); ++i) {
      const Id id = filter.configurations[i];
      const auto it = std::find_if(all.begin(), all.end(), [id](const auto& c) { return c.id == id; });
      if (it == all.end()) {
        throw invalid_field(
            "configurations[" + std::to_string(i) + "]",
            "configuration " + std::to_string(id) + " is not one of aircraft " + std::to_string(aircraft_id));
      }
      setup.configurations.push_back(*it);
    }
  }
  setup.participants = store::buildup_participants(*conn, filter);
  auto cursor = std::make_unique<store::BuildupCursor>(std::move(conn), filter);
  auto exporter = std::make_shared<BuildupExport>(std::move(setup), std::move(cursor));

  Response r;
  r.content_type = format == "csv" ? "text/csv; charset=utf-8" : "application/json";
  r.stream = [exporter](std::string& out) { return exporter->next(out); };
  r.with_header("content-disposition",
                "attachment; filename=\"buildup-aircraft-" + std::to_string(aircraft_id) + "." + format + "\"");
  return r;
}

}  // namespace

void add_export_routes(std::vector<Route>& routes) {
  routes.push_back({Method::get, "/api/v1/aircraft/{id}/buildup", Permission::any_role(), 0,
                    "Component build-up export (?format=csv|json, ?de_deg= ?da_deg= ?dr_deg=, ?configurations=1,2)",
                    get_buildup});
}

}  // namespace rotary::api

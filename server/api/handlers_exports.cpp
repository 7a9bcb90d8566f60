// Batch exports that may be larger than is sensible to build in memory: streamed in
// pieces from a reader connection of their own.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>

#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/text/number_text.hpp"
#include "server/api/buildup_export.hpp"
#include "server/api/export_limit.hpp"
#include "server/api/handler_support.hpp"
#include "server/api/services.hpp"
#include "server/json/json_text.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"

namespace rotary::api {
namespace {

using store::Id;

std::optional<double> control_query(const RouteContext& ctx, std::string_view name) {
  const auto v = ctx.query(name);
  if (!v) return std::nullopt;
  const auto d = analysis::parse_double(*v);
  if (!d || !std::isfinite(*d) || std::abs(*d) > 90.0) {
    throw json::FieldError(std::string(name),
                           "must be a deflection in degrees within ±90, not '" + std::string(*v) + "'");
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
      throw json::FieldError("configurations[" + std::to_string(i) + "]",
                             "must be a configuration id, not '" + std::string(item) + "'");
    }
    ids.push_back(id);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return ids;
}

// A place among the exports streaming now (null when exports are not limited), or
// the 503 that says to come back.
std::shared_ptr<void> export_place(Services& s) {
  if (s.exports == nullptr) return nullptr;
  auto place = s.exports->try_acquire();
  if (!place) {
    throw ApiError(503, "too-many-exports", "Service busy",
                   std::to_string(s.exports->max()) + " exports are streaming already; retry in a few seconds")
        .with_header("retry-after", "5");
  }
  return place;
}

Response get_buildup(Services& s, const RouteContext& ctx) {
  const Id aircraft_id = ctx.id("id");
  const std::string format(ctx.query("format").value_or("csv"));
  if (format != "json" && format != "csv") throw json::FieldError("format", "must be csv or json");
  store::BuildupFilter filter;
  filter.aircraft_id = aircraft_id;
  filter.de_deg = control_query(ctx, "de_deg");
  filter.da_deg = control_query(ctx, "da_deg");
  filter.dr_deg = control_query(ctx, "dr_deg");
  filter.configurations = configurations_query(ctx);

  auto place = export_place(s);  // before the connection it bounds
  auto conn = s.store.open_reader();
  // One snapshot for the header and every condition after it.
  conn->exec("BEGIN");
  BuildupExportSetup setup;
  setup.format = format == "csv" ? ExportFormat::csv : ExportFormat::json;
  setup.aircraft = store::require(store::find_aircraft(*conn, aircraft_id), "aircraft", aircraft_id);
  const auto all = store::list_configurations(*conn, aircraft_id);
  if (filter.configurations.empty()) {
    setup.configurations = all;
  } else {
    for (std::size_t i = 0; i < filter.configurations.size(); ++i) {
      const Id id = filter.configurations[i];
      const auto it = std::find_if(all.begin(), all.end(), [id](const auto& c) { return c.id == id; });
      if (it == all.end()) {
        throw json::FieldError(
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
  r.stream = [exporter, place](std::string& out) { return exporter->next(out); };
  r.with_header("content-disposition",
                "attachment; filename=\"buildup-aircraft-" + std::to_string(aircraft_id) + "." + format + "\"");
  return r;
}

// A dataset whole, as the coefficient-table CSV or as JSON, a piece at a time.
class DatasetExport {
 public:
  DatasetExport(store::DatasetRecord dataset, bool csv, bool with_uncertainty,
                std::unique_ptr<store::PointCursor> cursor)
      : dataset_(std::move(dataset)), csv_(csv), with_u_(with_uncertainty), cursor_(std::move(cursor)) {}

  bool next(std::string& out) {
    if (!begun_) {
      begun_ = true;
      if (csv_) {
        out += "# dataset " + std::to_string(dataset_.id) + ", configuration " + dataset_.configuration_name +
               ", exported by rotaryd; body axes about the MRC\n";
        analysis::append_table_header(out, with_u_);
      } else {
        out += "{\"dataset\":" + json::to_json_text(to_json(dataset_)) + ",\"points\":[";
      }
    }
    const std::size_t limit = out.size() + 64 * 1024;
    while (out.size() < limit) {
      if (!cursor_->next(point_)) {
        // The last line says the table is whole: a cut-off download is then plain to see.
        out += csv_ ? "# end of dataset " + std::to_string(dataset_.id) + ": " + std::to_string(written_) + " points\n"
                    : "]}";
        return false;
      }
      if (csv_) {
        analysis::append_table_row(out, dataset_.configuration_name, point_.point, with_u_);
      } else {
        if (written_ > 0) out += ',';
        out += json::to_json_text(to_json(point_));
      }
      ++written_;
    }
    return true;
  }

 private:
  store::DatasetRecord dataset_;
  bool csv_;
  bool with_u_;
  std::unique_ptr<store::PointCursor> cursor_;
  store::StoredPoint point_;
  bool begun_ = false;
  std::int64_t written_ = 0;
};

Response get_points(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const std::string format(ctx.query("format").value_or("json"));
  if (format != "json" && format != "csv") throw json::FieldError("format", "must be json or csv");
  auto place = export_place(s);  // before the connection it bounds
  auto conn = s.store.open_reader();
  conn->exec("BEGIN");  // the header and every point from one snapshot
  const auto d = store::require(store::find_dataset(*conn, id), "dataset", id);
  const bool csv = format == "csv";
  const bool with_u = csv && store::dataset_has_uncertainty(*conn, id);
  auto exporter =
      std::make_shared<DatasetExport>(d, csv, with_u, std::make_unique<store::PointCursor>(std::move(conn), id));
  Response r;
  r.content_type = csv ? "text/csv; charset=utf-8" : "application/json";
  r.stream = [exporter, place](std::string& out) { return exporter->next(out); };
  if (csv) r.with_header("content-disposition", "attachment; filename=\"dataset-" + std::to_string(id) + ".csv\"");
  return r;
}

}  // namespace

void add_export_routes(std::vector<Route>& routes) {
  routes.push_back({Method::get, "/api/v1/datasets/{id}/points", Permission::any_role(), 0,
                    "A dataset's points (?format=json|csv), streamed", get_points});
  routes.push_back({Method::get, "/api/v1/aircraft/{id}/buildup", Permission::any_role(), 0,
                    "Component build-up export (?format=csv|json, ?de_deg= ?da_deg= ?dr_deg=, ?configurations=1,2)",
                    get_buildup});
}

}  // namespace rotary::api

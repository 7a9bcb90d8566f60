// Health, metrics and the OpenAPI document.
#include "server/api/assets.hpp"
#include "server/api/export_limit.hpp"
#include "server/api/handler_support.hpp"
#include "server/api/metrics.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"
#include "server/trainers/session_service.hpp"

namespace rotary::api {
namespace {

// Below this the health says so: a run's raw data is tens to hundreds of MiB.
constexpr std::uintmax_t low_disk_bytes = std::uintmax_t{1} << 30;

Response health(Services& s, const RouteContext&) {
  // A read proves the database answers, not only that the process is alive.
  bool db_ok = true;
  try {
    s.store.read([](store::Connection& c) { c.cached("SELECT 1").step(); });
  } catch (const std::exception&) {
    db_ok = false;
  }
  boost::json::object body{{"version", s.version}, {"schema_version", s.store.schema_version()}};
  boost::json::array warnings;
  const auto check = s.store.last_check();
  if (check) body["integrity"] = check_json(*check);
  const bool damaged = check && !check->ok;
  if (damaged) warnings.emplace_back("the database failed its last check: restore the last backup");
  if (const auto free = s.store.disk_free_bytes()) {
    body["disk_free_bytes"] = *free;
    if (*free < low_disk_bytes) {
      warnings.emplace_back("less than 1 GiB free on the database's disk: runs that do not fit are refused (507)");
    }
  }
  const auto readers = s.store.reader_counts();
  body["database_readers"] = {{"idle", readers.idle}, {"in_use", readers.leased}};
  if (s.exports) body["exports"] = {{"streaming", s.exports->active()}, {"max", s.exports->max()}};
  const bool ok = db_ok && !damaged;
  body["status"] = !ok ? (damaged ? "damaged" : "unavailable") : (warnings.empty() ? "ok" : "degraded");
  body["warnings"] = std::move(warnings);
  return json_response(ok ? 200 : 503, body);
}

Response metrics(Services& s, const RouteContext&) {
  const auto points = s.store.read([](store::Connection& c) { return store::count_points(c); });
  Response r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  std::vector<Metrics::Gauge> gauges{
      {"rotary_points_stored", "Test points in the database.", static_cast<double>(points)},
      {"rotary_active_tokens", "API tokens that are not revoked.", static_cast<double>(s.tokens.size())}};
  if (s.sessions != nullptr) {
    const auto t = s.sessions->stats();
    const auto count = [](std::uint64_t v) { return static_cast<double>(v); };
    gauges.insert(
        gauges.end(),
        {{"rotary_trainer_sessions_live", "Trainer sessions waiting or flying.", static_cast<double>(t.live)},
         {"rotary_trainer_frames_sent", "State frames stepped and handed to the pilots' sockets.",
          count(t.frames_sent)},
         {"rotary_trainer_frames_late_1ms", "State frames stepped over 1 ms after they fell due.", count(t.late_1ms)},
         {"rotary_trainer_frames_late_2ms", "State frames stepped over 2 ms after they fell due.", count(t.late_2ms)},
         {"rotary_trainer_ticks_caught_up", "Ticks that stepped more than one frame (the stepper fell behind).",
          count(t.caught_up)},
         {"rotary_trainer_frames_conflated", "State frames replaced before a slow client took them (ended sessions).",
          count(t.conflated)},
         {"rotary_trainer_frame_lateness_max_seconds", "The latest a frame was stepped after it fell due.",
          t.max_lateness_s}});
  }
  r.body = s.metrics.render(gauges);
  return r;
}

Response openapi(Services&, const RouteContext&) {
  Response r;
  r.content_type = "application/json";
  r.body = std::string(openapi_document());
  return r;
}

}  // namespace

boost::json::object check_json(const store::CheckResult& r) {
  boost::json::array problems;
  for (const auto& p : r.problems) problems.emplace_back(p);
  return {{"kind", r.kind == store::CheckKind::quick ? "quick_check" : "integrity_check"},
          {"ok", r.ok},
          {"problems", std::move(problems)},
          {"seconds", r.seconds},
          {"checked_at", r.checked_at}};
}

void add_system_routes(std::vector<Route>& routes) {
  routes.push_back({Method::get, "/api/v1/health", Permission::public_access(), 0, "Liveness and versions", health});
  routes.push_back({Method::get, "/metrics", Permission::any_role(), 0, "Prometheus metrics", metrics});
  routes.push_back(
      {Method::get, "/api/v1/openapi.json", Permission::any_role(), 0, "This API as OpenAPI 3.1", openapi});
}

}  // namespace rotary::api

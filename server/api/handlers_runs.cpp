// Runs: start, follow, abort, resume, reduce again.
#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "acquisition/rig_simulator.hpp"
#include "acquisition/run_spec.hpp"
#include "server/api/handler_support.hpp"
#include "server/api/idempotency.hpp"
#include "server/events/event_hub.hpp"
#include "server/runs/run_json.hpp"
#include "server/runs/run_manager.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/run_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::api {
namespace {

using store::Connection;
using store::Id;
namespace acq = acquisition;

constexpr std::size_t max_matrix_points = 20'000;

runs::RunManager& run_manager(Services& s) {
  if (s.runs == nullptr) throw ApiError(503, "unavailable", "Service unavailable", "runs are not available here");
  return *s.runs;
}

std::vector<double> read_axis(json::FieldReader& m, std::string_view key, double lo, double hi) {
  auto v = m.number_array(key, 1000);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] < lo || v[i] > hi) {
      throw json::FieldError(m.path_of(key) + "[" + std::to_string(i) + "]",
                             "must be within [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }
  std::set<double> distinct(v.begin(), v.end());
  if (distinct.size() != v.size()) throw json::FieldError(m.path_of(key), "repeats a value");
  return v;
}

acq::RunSpec read_run_spec(const boost::json::value& body) {
  json::FieldReader r(body, "");
  acq::RunSpec s;
  s.configuration_id = r.integer("configuration_id");
  const auto kind = r.optional_string("kind").value_or("wind_on");
  if (kind != "wind_on" && kind != "tare") throw json::FieldError("kind", "must be \"wind_on\" or \"tare\"");
  s.kind = kind == "tare" ? acq::PointKind::tare : acq::PointKind::wind_on;
  if (r.has("controls")) s.controls = json::read_controls(r.object("controls"));
  json::FieldReader m = r.object("matrix");
  s.alpha_deg = read_axis(m, "alpha_deg", -90.0, 90.0);
  s.beta_deg = read_axis(m, "beta_deg", -45.0, 45.0);
  s.omega_b_2v = read_axis(m, "omega_b_2v", -1.0, 1.0);
  m.finish();
  if (s.alpha_deg.size() * s.beta_deg.size() * s.omega_b_2v.size() > max_matrix_points) {
    throw json::FieldError("matrix", "has more than " + std::to_string(max_matrix_points) + " points");
  }
  s.revolutions = ranged<std::uint32_t>(r, "revolutions", 10, 1, 1000);
  s.sample_rate_hz = ranged<double>(r, "sample_rate_hz", 1000.0, 10.0, 50'000.0);
  if (r.has("tunnel")) {
    json::FieldReader t = r.object("tunnel");
    s.velocity_m_s = ranged<double>(t, "velocity_m_s", 25.0, 1.0, 100.0);
    t.finish();
  }
  const auto source = r.optional_string("source").value_or("simulated");
  if (source != "simulated" && source != "external")
    throw json::FieldError("source", "must be \"simulated\" or \"external\"");
  s.external = source == "external";
  s.rig = r.optional_string("rig").value_or("sim-1");
  if (!valid_rig_id(s.rig)) throw json::FieldError("rig", "must be 1 to 64 letters, digits, '-', '_' or '.'");
  s.seed = static_cast<std::uint64_t>(ranged<std::int64_t>(r, "seed", 1, 0, 9.0e15));
  if (r.has("truth")) {
    json::FieldReader t = r.object("truth");
    if (t.has("dataset_id")) {
      s.truth.kind = acq::TruthSpec::Kind::dataset;
      s.truth.dataset_id = t.integer("dataset_id");
    } else {
      s.truth.model = t.string("model");
      if (s.truth.model == "gtm-t2") {
        s.truth.kind = acq::TruthSpec::Kind::gtm_t2;
      } else if (s.truth.model == "trainer") {
        s.truth.kind = acq::TruthSpec::Kind::analytic;
      } else {
        throw json::FieldError("truth.model", "must be \"gtm-t2\" or \"trainer\"");
      }
    }
    t.finish();
  }
  const auto pace = r.optional_string("pace").value_or("realtime");
  if (pace != "realtime" && pace != "fast") throw json::FieldError("pace", "must be \"realtime\" or \"fast\"");
  s.fast = pace == "fast";
  r.finish();
  return s;
}

Response run_queued_response(const store::RunRecord& record) {
  Response r = json_response(202, boost::json::object{{"id", record.id}, {"state", store::name(record.state)}});
  r.with_header("location", "/api/v1/runs/" + std::to_string(record.id));
  return r;
}

// A run whose raw data would not fit on the database's disk is refused before it
// is queued (it would fail part way, with the tunnel booked).
void check_disk_room(Services& s, const acq::RunSpec& spec) {
  const auto free = s.store.disk_free_bytes();
  if (!free) return;
  const auto model = s.store.read([&](Connection& c) {
    const auto cfg = store::find_configuration(c, spec.configuration_id);
    if (!cfg) {
      throw json::FieldError("configuration_id",
                             "configuration " + std::to_string(spec.configuration_id) + " does not exist");
    }
    const auto aircraft = store::require(store::find_aircraft(c, cfg->aircraft_id), "aircraft", cfg->aircraft_id);
    return runs::model_geometry_of(cfg->model_json, aircraft.reference);
  });
  constexpr std::uint64_t reserve_bytes = std::uint64_t{64} << 20;  // the database's own growth, the WAL
  const std::uint64_t need = acq::raw_bytes_estimate(acq::plan_for(0, spec, model, nullptr));
  if (need + reserve_bytes > *free) {
    throw ApiError(507, "disk-full", "Insufficient storage",
                   "the run's raw data (about " + std::to_string(need >> 20) + " MiB) would not fit in the " +
                       std::to_string(*free >> 20) +
                       " MiB free on the database's disk (with 64 MiB kept in reserve): free space, or take a "
                       "smaller matrix, fewer revolutions or a lower sample rate");
  }
}

Response start_run(Services& s, const RouteContext& ctx) {
  auto& manager = run_manager(s);
  const acq::RunSpec spec = read_run_spec(parse_json_body(ctx.http));
  check_disk_room(s, spec);
  if (spec.truth.kind == acq::TruthSpec::Kind::dataset && spec.kind == acq::PointKind::wind_on) {
    const auto points = s.store.read([&](Connection& c) {
      if (!store::find_dataset(c, spec.truth.dataset_id)) {
        throw json::FieldError("truth.dataset_id",
                               "dataset " + std::to_string(spec.truth.dataset_id) + " does not exist");
      }
      return store::list_points(c, spec.truth.dataset_id);
    });
    std::vector<analysis::TestPoint> tp;
    for (const auto& p : points) tp.push_back(p.point);
    try {
      (void)acq::grid_truth(tp);
    } catch (const std::invalid_argument& e) {
      throw json::FieldError("truth.dataset_id", e.what());
    }
  }
  const Idempotency idempotency(ctx);
  std::optional<Response> replayed;
  const auto record = s.store.write([&](Connection& c) -> std::optional<store::RunRecord> {
    if ((replayed = idempotency.replay(c))) return std::nullopt;
    if (!store::find_configuration(c, spec.configuration_id)) {
      throw json::FieldError("configuration_id",
                             "configuration " + std::to_string(spec.configuration_id) + " does not exist");
    }
    const Id id =
        runs::insert_queued_run(c, spec, ctx.principal ? std::optional(ctx.principal->token_id) : std::nullopt);
    store::append_audit(c, audit_entry(ctx, "run.start", "runs/" + std::to_string(id),
                                       {{"configuration_id", spec.configuration_id},
                                        {"kind", store::name(runs::run_kind_of(spec))},
                                        {"rig", spec.rig}}));
    auto rec = *store::find_run(c, id);
    idempotency.remember(c, run_queued_response(rec));
    return rec;
  });
  if (replayed) return std::move(*replayed);
  manager.publish_run(*record);
  manager.queued(record->rig);
  return run_queued_response(*record);
}

Response list_runs(Services& s, const RouteContext& ctx) {
  std::optional<store::RunState> state;
  if (auto q = ctx.query("state")) {
    state = store::run_state_from_name(*q);
    if (!state) {
      throw bad_request("state must be queued, running, completed, aborted, interrupted or failed, not '" +
                        std::string(*q) + "'");
    }
  }
  std::int64_t limit = 200;
  if (auto q = ctx.query("limit")) {
    try {
      limit = std::stoll(std::string(*q));
    } catch (const std::exception&) {
      limit = -1;
    }
    if (limit < 1 || limit > 10'000) throw bad_request("limit must be an integer from 1 to 10000");
  }
  return s.store.read([&](Connection& c) {
    boost::json::array items;
    for (const auto& r : store::list_runs(c, state, limit)) items.push_back(runs::to_json(r));
    return json_response(200, boost::json::object{{"runs", std::move(items)}});
  });
}

Response get_run(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  // Read before the run: every event after this id happened after the state below
  // was read, so a client that follows /events?since=events_after misses nothing.
  const std::uint64_t events_after = s.events != nullptr ? s.events->published() : 0;
  boost::json::object o = s.store.read([&](Connection& c) {
    const auto r = store::require(store::find_run(c, id), "run", id);
    boost::json::object out = runs::to_json(r);
    out["spec"] = boost::json::parse(r.spec_json);
    if (r.token_id) {
      if (const auto t = store::find_token(c, *r.token_id)) out["started_by"] = t->name;
    }
    return out;
  });
  o["events_after"] = events_after;
  o["current_point"] = nullptr;
  if (s.runs != nullptr) {
    if (const auto p = s.runs->current_point(id)) {
      o["current_point"] = {{"seq", p->point},
                            {"alpha_deg", p->alpha_deg},
                            {"beta_deg", p->beta_deg},
                            {"omega_b_2v", p->omega_b_2v},
                            {"omega_rad_s", p->omega_rad_s}};
    }
  }
  return json_response(200, o);
}

Response list_run_points(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  return s.store.read([&](Connection& c) {
    store::require(store::find_run(c, id), "run", id);
    boost::json::array items;
    for (const auto& p : store::list_run_points(c, id)) items.push_back(runs::to_json(p));
    return json_response(200, boost::json::object{{"run_id", id}, {"points", std::move(items)}});
  });
}

template <class F>
Response run_action(Services& s, const RouteContext& ctx, F&& action) {
  const Id id = ctx.id("id");
  auto& manager = run_manager(s);
  try {
    return action(manager, id);
  } catch (const runs::RunStateError& e) {
    throw conflict(e.what());
  }
}

Response abort_run(Services& s, const RouteContext& ctx) {
  return run_action(s, ctx, [&](runs::RunManager& m, Id id) {
    return json_response(200, runs::to_json(m.abort(id, audit_entry(ctx, "run.abort", "runs/" + std::to_string(id)))));
  });
}

Response resume_run(Services& s, const RouteContext& ctx) {
  return run_action(s, ctx, [&](runs::RunManager& m, Id id) {
    return json_response(202,
                         runs::to_json(m.resume(id, audit_entry(ctx, "run.resume", "runs/" + std::to_string(id)))));
  });
}

Response reduce_run(Services& s, const RouteContext& ctx) {
  return run_action(s, ctx, [&](runs::RunManager& m, Id id) {
    const auto summary = m.reduce_again(id, audit_entry(ctx, "run.reduce", "runs/" + std::to_string(id)));
    return json_response(200, boost::json::object{{"run_id", id},
                                                  {"points_reduced", summary.reduced},
                                                  {"points_without_raw", summary.without_raw},
                                                  {"points_flagged", summary.flagged}});
  });
}

}  // namespace

void add_run_routes(std::vector<Route>& routes) {
  const auto ops = Permission::only({role_operator});
  const auto any = Permission::any_role();
  routes.push_back({Method::post, "/api/v1/runs", ops, default_body_limit, "Start (queue) a run", start_run});
  routes.push_back({Method::get, "/api/v1/runs", any, 0, "List runs, newest first", list_runs});
  routes.push_back({Method::get, "/api/v1/runs/{id}", any, 0, "A run: state, progress, current set-point", get_run});
  routes.push_back({Method::get, "/api/v1/runs/{id}/points", any, 0, "The reduced points of a run", list_run_points});
  routes.push_back({Method::post, "/api/v1/runs/{id}/abort", ops, 0, "Abort a queued or running run", abort_run});
  routes.push_back(
      {Method::post, "/api/v1/runs/{id}/resume", ops, 0, "Resume a run from its first unfinished point", resume_run});
  routes.push_back({Method::post, "/api/v1/runs/{id}/reduce", ops, 0,
                    "Reduce a run again from its raw blocks with the current calibration and tares", reduce_run});
}

}  // namespace rotary::api

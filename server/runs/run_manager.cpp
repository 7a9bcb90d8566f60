#include "server/runs/run_manager.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <ctime>

#include "acquisition/rig_simulator.hpp"
#include "server/json/json_text.hpp"
#include "server/runs/admission.hpp"
#include "server/runs/in_process_rig.hpp"
#include "server/runs/run_json.hpp"
#include "server/runs/utc_text.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/require.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::runs {

using acquisition::PointBegin;
using acquisition::PointKind;
using Clock = std::chrono::steady_clock;

struct RunManager::ActiveRun {
  explicit ActiveRun(RunContext c) : ctx(std::move(c)), points_done(ctx.run.points_done) {}
  RunContext ctx;          // the zero is filled in under point_mutex
  std::mutex point_mutex;  // one point of the run stored at a time
  std::mutex m;            // guards what follows
  std::condition_variable cv;
  bool abort = false;
  bool stop = false;
  bool finished = false;
  std::int64_t points_done = 0;
  std::optional<PointBegin> current;
  std::optional<store::AuditEntry> abort_audit;
};

struct RunManager::Rig {
  std::string id;
  std::thread thread;
  bool wake = false;
};

using store::RunState;

store::RunKind run_kind_of(const acquisition::RunSpec& spec) {
  return spec.kind == PointKind::tare ? store::RunKind::tare : store::RunKind::wind_on;
}

store::RigRecord ensure_rig(store::Connection& c, const std::string& rig) {
  const acquisition::RigCharacteristics simulated;
  return store::get_or_create_rig(c, rig, json::to_json_text(acquisition::to_json(simulated.balance)),
                                  simulated.saturation_mv_v);
}

store::Id insert_queued_run(store::Connection& c, const acquisition::RunSpec& spec, std::optional<store::Id> token_id) {
  store::NewRun nr;
  nr.configuration_id = spec.configuration_id;
  nr.kind = run_kind_of(spec);
  nr.source = spec.external ? store::RunSource::external : store::RunSource::simulated;
  nr.rig = spec.rig;
  nr.controls = spec.controls;
  nr.spec_json = json::to_json_text(acquisition::to_json(spec));
  nr.points_total = static_cast<std::int64_t>(acquisition::run_point_count(spec));
  if (spec.kind == PointKind::wind_on) {
    nr.dataset_id = store::find_or_create_dataset(c, spec.configuration_id, spec.controls, "run");
  }
  nr.token_id = token_id;
  return store::insert_run(c, nr);
}

RunManager::RunManager(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log,
                       RunManagerOptions options)
    : store_(store), events_(events), log_(std::move(log)), options_(options) {}

RunManager::~RunManager() { stop(); }

void RunManager::start() {
  const auto interrupted = store_.write([](store::Connection& c) { return store::interrupt_running_runs(c); });
  for (auto id : interrupted) log_->warn("run {} was running when the daemon stopped: now interrupted", id);
  prune_raw();
  const auto queued_runs = store_.read([](store::Connection& c) { return store::queued_runs(c); });
  for (const auto& r : queued_runs) queued(r.rig);
}

void RunManager::stop() {
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    for (auto& [id, a] : active_) {
      std::lock_guard l(a->m);
      a->stop = true;
      a->cv.notify_all();
    }
    for (auto& [id, rig] : rigs_) threads.push_back(std::move(rig->thread));
  }
  changed_.notify_all();
  for (auto& t : threads) {
    if (t.joinable()) t.join();
  }
}

void RunManager::queued(const std::string& rig_id) {
  std::lock_guard lock(mutex_);
  if (stopping_) return;
  auto& rig = rigs_[rig_id];
  if (!rig) {
    rig = std::make_unique<Rig>();
    rig->id = rig_id;
    rig->thread = std::thread([this, r = rig.get()] { rig_loop(*r); });
  }
  rig->wake = true;
  changed_.notify_all();
}

void RunManager::rig_loop(Rig& rig) {
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      rig.wake = false;
    }
    std::optional<store::RunRecord> next;
    try {
      next = store_.read([&](store::Connection& c) { return store::next_queued_run(c, rig.id); });
      if (next) execute(rig, *next);
    } catch (const std::exception& e) {
      log_->error("rig {}: {}", rig.id, e.what());
      if (next) {
        try {
          const auto rec = store_.write([&](store::Connection& c) {
            store::set_run_state(c, next->id, RunState::failed, e.what(), false, true);
            return *store::find_run(c, next->id);
          });
          publish_run(rec);
        } catch (const std::exception& e2) {
          log_->error("rig {}: run {} could not be marked failed: {}", rig.id, next->id, e2.what());
        }
      }
      // Not in a tight loop if the store itself is failing.
      std::unique_lock lock(mutex_);
      changed_.wait_for(lock, std::chrono::seconds(1), [&] { return stopping_; });
      continue;
    }
    if (next) continue;
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return stopping_ || rig.wake; });
  }
}

void RunManager::execute(Rig& rig, const store::RunRecord& queued_run) {
  // The run is registered before it is marked running: a rig that sees it running
  // and connects at once must find it.
  auto active = std::make_shared<ActiveRun>(
      store_.read([&](store::Connection& c) { return load_run_context(c, queued_run.id); }));
  if (active->ctx.run.state != RunState::queued) return;
  {
    std::lock_guard lock(mutex_);
    active_[queued_run.id] = active;
    if (stopping_) active->stop = true;
  }
  // Queued → running, unless an abort got there first.
  const auto started = store_.write([&](store::Connection& c) -> std::optional<store::RunRecord> {
    const auto r = store::find_run(c, queued_run.id);
    if (!r || r->state != RunState::queued) return std::nullopt;
    ensure_rig(c, r->rig);
    const std::string message =
        r->source == store::RunSource::external ? "waiting for rig " + r->rig + " to stream" : "";
    store::set_run_state(c, r->id, RunState::running, message, true, false);
    return store::find_run(c, r->id);
  });
  if (!started) {
    {
      std::lock_guard lock(mutex_);
      active_.erase(queued_run.id);
    }
    std::lock_guard l(active->m);
    active->finished = true;  // an abort waiting for it returns
    active->cv.notify_all();
    return;
  }
  publish_run(*started);
  log_->info("run {} started on rig {} ({} of {} points done)", queued_run.id, rig.id, active->points_done,
             active->ctx.run.points_total);
  std::string failure;
  try {
    if (active->ctx.run.source == store::RunSource::simulated) {
      stream_simulated(*active);
    } else {
      wait_external(*active);
    }
  } catch (const std::exception& e) {
    failure = e.what();
    log_->error("run {} failed: {}", queued_run.id, failure);
  }
  std::unique_lock l(active->m);
  const bool all_done = active->points_done >= active->ctx.run.points_total;
  RunState state = RunState::completed;
  std::string message;
  if (!failure.empty()) {
    state = RunState::failed;
    message = failure;
  } else if (active->abort) {
    state = RunState::aborted;
    message = "aborted by the operator at point " + std::to_string(active->points_done);
  } else if (!all_done) {
    state = RunState::interrupted;
    message = "the daemon was stopped at point " + std::to_string(active->points_done);
  }
  l.unlock();
  finish(*active, state, message);
  prune_raw();
}

void RunManager::finish(ActiveRun& active, RunState state, const std::string& message) {
  std::optional<store::AuditEntry> audit;
  {
    std::lock_guard l(active.m);
    audit = active.abort_audit;
  }
  const auto rec = store_.write([&](store::Connection& c) {
    store::set_run_state(c, active.ctx.run.id, state, message, false, true);
    if (audit && state == RunState::aborted) store::append_audit(c, *audit);
    return *store::find_run(c, active.ctx.run.id);
  });
  {
    // No longer active before anyone waiting on it learns it finished: an abort or
    // resume that follows must see the run as it is stored.
    std::lock_guard lock(mutex_);
    active_.erase(active.ctx.run.id);
  }
  {
    std::lock_guard l(active.m);
    active.finished = true;
    active.current.reset();
  }
  active.cv.notify_all();
  publish_run(rec);
  log_->info("run {} {}{}{}", rec.id, store::name(state), message.empty() ? "" : ": ", message);
}

void RunManager::stream_simulated(ActiveRun& active) {
  const auto& spec = active.ctx.spec;
  const auto cfg =
      store_.read([&](store::Connection& c) { return store::find_configuration(c, active.ctx.run.configuration_id); });
  const auto truth = acquisition::truth_for(spec, cfg ? cfg->components : std::vector<std::string>{}, [&] {
    const auto stored = store_.read([&](store::Connection& c) { return store::list_points(c, spec.truth.dataset_id); });
    std::vector<analysis::TestPoint> points;
    for (const auto& p : stored) points.push_back(p.point);
    return points;
  });
  const acquisition::RigSimulator sim(acquisition::rig_for(spec),
                                      acquisition::plan_for(active.ctx.run.id, spec, active.ctx.model, truth));
  std::size_t first = 0;
  {
    std::lock_guard l(active.m);
    first = static_cast<std::size_t>(active.points_done);
  }
  // A fast run only looks for an abort; a paced one waits for each frame's time.
  const auto pace = [&](Clock::time_point point_start, double t_s) {
    std::unique_lock l(active.m);
    if (!spec.fast) {
      const auto when = point_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_s));
      active.cv.wait_until(l, when, [&] { return active.abort || active.stop; });
    }
    return !(active.abort || active.stop);
  };
  stream_in_process(*this, expected_rig_id(active.ctx.run), sim, first, pace);
}

void RunManager::wait_external(ActiveRun& active) {
  std::unique_lock l(active.m);
  active.cv.wait(l, [&] { return active.abort || active.stop || active.points_done >= active.ctx.run.points_total; });
}

std::shared_ptr<RunManager::ActiveRun> RunManager::active_run(store::Id run_id) const {
  std::lock_guard lock(mutex_);
  const auto it = active_.find(run_id);
  return it == active_.end() ? nullptr : it->second;
}

bool RunManager::still_running(store::Id run_id) const {
  const auto a = active_run(run_id);
  if (!a) return false;
  // finish() stores the final state before it lets go of the run: a client that saw
  // "completed" and at once asks for more must not be told the run is running.
  const bool ended_in_store = store_.read([&](store::Connection& c) {
    const auto r = store::find_run(c, run_id);
    return r && !store::active(r->state);
  });
  if (!ended_in_store) return true;
  std::unique_lock l(a->m);
  return !a->cv.wait_for(l, std::chrono::seconds(5), [&] { return a->finished; });
}

std::optional<PointBegin> RunManager::current_point(store::Id run_id) const {
  const auto a = active_run(run_id);
  if (!a) return std::nullopt;
  std::lock_guard l(a->m);
  return a->current;
}

PointSink::Admission RunManager::admit(const std::string& rig_id, const PointBegin& b) {
  const auto id = static_cast<store::Id>(b.run_id);
  const auto a = active_run(id);
  Admission answer;
  if (!a) {
    const auto run = store_.read([&](store::Connection& c) { return store::find_run(c, id); });
    if (!run)
      return {Admission::Kind::refuse, acquisition::ErrorCode::unknown_run,
              "run " + std::to_string(id) + " does not exist", 0};
    answer = check_point_begin_idle(*run, rig_id, b);
  } else {
    std::lock_guard l(a->m);
    answer = check_point_begin(a->ctx.run, a->ctx.spec, a->points_done, rig_id, b);
    if (answer.kind == Admission::Kind::accept) a->current = b;
  }
  if (answer.kind == Admission::Kind::already_stored) {
    const auto p = store_.read([&](store::Connection& c) { return store::find_run_point(c, id, b.point); });
    answer.test_point_id = p && p->test_point_id ? static_cast<std::uint64_t>(*p->test_point_id) : 0;
  }
  return answer;
}

acquisition::Ack RunManager::complete(const std::string& rig_id, CompletedPoint&& p) {
  using acquisition::AckStatus;
  const auto id = static_cast<store::Id>(p.begin.run_id);
  const auto a = active_run(id);
  acquisition::Ack ack{p.begin.run_id, p.begin.point, AckStatus::rejected, 0, ""};
  if (!a || expected_rig_id(a->ctx.run) != rig_id) {
    ack.message = "run " + std::to_string(id) + " is not running on this rig any more";
    return ack;
  }
  std::lock_guard serial(a->point_mutex);
  {
    std::lock_guard l(a->m);
    if (p.begin.point < a->points_done) {
      ack.status = AckStatus::already_stored;
      ack.message = "already stored";
      return ack;
    }
    if (p.begin.point != a->points_done || a->finished) {
      ack.message = "run " + std::to_string(id) + " needs point " + std::to_string(a->points_done) + " next";
      return ack;
    }
  }
  const bool closing = acquisition::is_closing_zero(a->ctx.spec, p.begin.point);
  const StoredOutcome out =
      store_.write([&](store::Connection& c) { return reduce_and_store(c, a->ctx, p, options_.keep_raw); });
  // The closing zero ends the run: every point is then reduced again against the
  // zero interpolated in time between the opening and closing ones (the rig's ack
  // waits for it). A failure there keeps the zero and the points as they were
  // (flagged no_closing_zero); POST /runs/{id}/reduce can try again.
  std::optional<RereductionSummary> rereduced;
  if (closing) {
    try {
      rereduced = store_.write([&](store::Connection& c) { return rereduce_run(c, id); });
      if (rereduced->without_raw > 0) {
        log_->warn("run {}: {} points have no raw blocks and keep the opening zero alone", id, rereduced->without_raw);
      }
    } catch (const std::exception& e) {
      log_->error("run {}: the reduction against the closing zero failed: {}", id, e.what());
    }
  }
  if (out.zero) (closing ? a->ctx.zeros.closing : a->ctx.zeros.opening) = out.zero;
  // Announced before the run thread is told the point is done: it may then store and
  // announce the run's end, which must not overtake the last point's events.
  events_.publish("point", json::to_json_text(point_event(out, a->ctx.run)));
  if (out.point && a->ctx.run.dataset_id && options_.dataset_changed) options_.dataset_changed(*a->ctx.run.dataset_id);
  if (rereduced) {
    if (a->ctx.run.dataset_id && options_.dataset_changed) options_.dataset_changed(*a->ctx.run.dataset_id);
    events_.publish("reduced", json::to_json_text(reduced_event(id, a->ctx.run.dataset_id, *rereduced)));
  }
  {
    std::lock_guard l(a->m);
    a->points_done = out.run_point.seq + 1;
    a->current.reset();
  }
  a->cv.notify_all();
  ack.status = AckStatus::stored;
  ack.test_point_id = out.run_point.test_point_id ? static_cast<std::uint64_t>(*out.run_point.test_point_id) : 0;
  ack.message = acquisition::flag_names(out.run_point.flags);
  return ack;
}

store::RunRecord RunManager::abort(store::Id run_id, const store::AuditEntry& audit) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    // A run whose final state is stored is finished, not abortable: still_running
    // waits for it to let go, and the stored state answers below.
    if (const auto a = active_run(run_id); a && still_running(run_id)) {
      std::unique_lock l(a->m);
      a->abort = true;
      a->abort_audit = audit;
      a->cv.notify_all();
      if (!a->cv.wait_for(l, options_.abort_wait, [&] { return a->finished; })) {
        throw RunStateError("run " + std::to_string(run_id) + " did not stop within " +
                            std::to_string(options_.abort_wait.count()) + " ms; it will stop at the end of its point");
      }
      l.unlock();
      return store_.read([&](store::Connection& c) { return *store::find_run(c, run_id); });
    }
    // Not running here: a queued run is aborted in the database, unless its rig
    // has just picked it up (then it is active: go round again).
    const auto rec = store_.write([&](store::Connection& c) -> std::optional<store::RunRecord> {
      const auto r = store::require(store::find_run(c, run_id), "run", run_id);
      if (r.state == RunState::running) return std::nullopt;
      if (r.state != RunState::queued) {
        throw RunStateError("run " + std::to_string(run_id) + " is " + std::string(store::name(r.state)) +
                            "; only a queued or running run can be aborted");
      }
      store::set_run_state(c, run_id, RunState::aborted, "aborted by the operator before it started", false, true);
      store::append_audit(c, audit);
      return *store::find_run(c, run_id);
    });
    if (rec) {
      publish_run(*rec);
      return *rec;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw RunStateError("run " + std::to_string(run_id) + " is changing state; try again");
}

store::RunRecord RunManager::resume(store::Id run_id, const store::AuditEntry& audit) {
  if (still_running(run_id)) throw RunStateError("run " + std::to_string(run_id) + " is running");
  const auto rec = store_.write([&](store::Connection& c) {
    const auto r = store::require(store::find_run(c, run_id), "run", run_id);
    if (!store::resumable(r.state)) {
      throw RunStateError("run " + std::to_string(run_id) + " is " + std::string(store::name(r.state)) +
                          "; only an aborted, interrupted or failed run can be resumed");
    }
    if (r.points_done >= r.points_total) {
      throw RunStateError("run " + std::to_string(run_id) + " has all its points; nothing to resume");
    }
    store::set_run_state(c, run_id, RunState::queued, "resumed at point " + std::to_string(r.points_done), false,
                         false);
    store::append_audit(c, audit);
    return *store::find_run(c, run_id);
  });
  publish_run(rec);
  queued(rec.rig);
  return rec;
}

RereductionSummary RunManager::reduce_again(store::Id run_id, const store::AuditEntry& audit) {
  if (still_running(run_id)) {
    throw RunStateError("run " + std::to_string(run_id) + " is running; reduce it once it ends");
  }
  const auto [summary, rec] = store_.write([&](store::Connection& c) {
    const auto r = store::require(store::find_run(c, run_id), "run", run_id);
    if (store::active(r.state)) {
      throw RunStateError("run " + std::to_string(run_id) + " is " + std::string(store::name(r.state)) +
                          "; reduce it once it ends");
    }
    auto s = rereduce_run(c, run_id);
    store::append_audit(c, audit);
    return std::pair{s, *store::find_run(c, run_id)};
  });
  if (rec.dataset_id && options_.dataset_changed) options_.dataset_changed(*rec.dataset_id);
  events_.publish("reduced", json::to_json_text(reduced_event(run_id, rec.dataset_id, summary)));
  return summary;
}

void RunManager::publish_run(const store::RunRecord& r) { events_.publish("run", json::to_json_text(to_json(r))); }

void RunManager::prune_raw() {
  if (options_.raw_retention_days <= 0) return;
  const auto cutoff =
      iso_utc_ms(std::chrono::system_clock::now() - std::chrono::hours(24) * options_.raw_retention_days);
  const auto dropped = store_.write([&](store::Connection& c) { return store::prune_raw_blocks(c, cutoff); });
  if (dropped > 0) log_->info("raw blocks of runs finished before {}: {} dropped (retention)", cutoff, dropped);
}

}  // namespace rotary::runs

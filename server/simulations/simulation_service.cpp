#include "server/simulations/simulation_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "analysis/trainer/sixdof_normal_flight.hpp"
#include "server/json/json_text.hpp"
#include "server/simulations/history_codec.hpp"
#include "server/simulations/metrics_json.hpp"
#include "server/store/simulation_repository.hpp"
#include "server/store/store.hpp"

namespace rotary::simulations {

analysis::SpinMetrics metrics_of(const std::vector<HistoryRow>& rows, std::optional<double> recovery_at_s) {
  analysis::SpinMetricsInputs in;
  in.trace = spin_trace_of(rows);
  // Too short a trace to measure (a history that diverged at once, a trainer flight
  // that ended on its departure's row) is no spin, said the same way.
  if (in.trace.t_s.size() < 2) return {};
  in.recovery_start_s = recovery_at_s;
  return analysis::spin_metrics(in);
}

SimulationService::SimulationService(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log,
                                     SimulationServiceOptions options)
    : store_(store), events_(events), log_(std::move(log)), options_(options) {}

SimulationService::~SimulationService() { stop(); }

void SimulationService::start() {
  std::lock_guard lock(mutex_);
  if (!workers_.empty() || stopping_) return;
  for (std::size_t i = 0; i < std::max<std::size_t>(1, options_.threads); ++i) {
    workers_.emplace_back([this] { worker_loop(); });
  }
}

void SimulationService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (auto& [id, r] : running_) {
      if (r->cancel) continue;  // the user's cancel stands: stored as cancelled
      r->by_shutdown = true;
      r->cancel = true;
    }
  }
  cv_.notify_all();
  for (auto& w : workers_) {
    if (w.joinable()) w.join();
  }
  workers_.clear();
}

std::size_t SimulationService::waiting() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

store::Id SimulationService::submit(PreparedSimulation sim, const std::string& request_json,
                                    std::optional<store::Id> token_id) {
  {
    std::lock_guard lock(mutex_);
    if (queue_.size() >= options_.max_waiting) {
      throw QueueFull(std::to_string(queue_.size()) + " simulations are waiting already");
    }
  }
  const store::Id id = store_.write([&](store::Connection& c) {
    return store::insert_simulation(c, sim.aircraft_id, request_json, token_id,
                                    sim.trainer ? std::optional(sim.trainer->trainer_id) : std::nullopt);
  });
  {
    std::lock_guard lock(mutex_);
    queue_.push_back({id, std::move(sim)});
  }
  cv_.notify_one();
  publish(id, store::SimulationState::queued);
  return id;
}

std::size_t SimulationService::recover() {
  std::vector<store::SimulationRecord> left;
  store_.read([&](store::Connection& c) {
    for (const auto state : {store::SimulationState::running, store::SimulationState::queued}) {
      for (auto& r : store::simulations_in_state(c, state)) left.push_back(std::move(r));
    }
  });
  std::sort(left.begin(), left.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  std::size_t queued = 0;
  for (const auto& r : left) {
    try {
      PreparedSimulation sim = store_.read([&](store::Connection& c) { return preparer_(c, r.request_json); });
      // Queued again, in the store too: a cancel of it finds it queued.
      if (r.state == store::SimulationState::running) {
        store_.write([&](store::Connection& c) { store::requeue_simulation(c, r.id); });
      }
      {
        std::lock_guard lock(mutex_);
        queue_.push_back({r.id, std::move(sim)});
      }
      ++queued;
    } catch (const std::exception& e) {
      store_.write([&](store::Connection& c) {
        store::fail_simulation(c, r.id, std::string("could not be taken up again at start: ") + e.what());
      });
    }
  }
  cv_.notify_all();
  return queued;
}

SimulationService::CancelOutcome SimulationService::cancel(store::Id id, std::chrono::milliseconds wait) {
  std::unique_lock lock(mutex_);
  const auto queued = std::find_if(queue_.begin(), queue_.end(), [&](const Job& j) { return j.id == id; });
  if (queued != queue_.end()) {
    queue_.erase(queued);
    lock.unlock();
    store_.write([&](store::Connection& c) { store::cancel_queued_simulation(c, id); });
    publish(id, store::SimulationState::cancelled);
    return CancelOutcome::cancelled;
  }
  const auto running = running_.find(id);
  if (running == running_.end()) return CancelOutcome::not_active;
  running->second->cancel = true;
  // It may also have finished on its own meanwhile: the stored state says which.
  const bool stopped = finished_cv_.wait_for(lock, wait, [&] { return !running_.contains(id); });
  return stopped ? CancelOutcome::cancelled : CancelOutcome::stopping;
}

void SimulationService::run(store::Id id, const PreparedSimulation& sim) {
  auto running = std::make_shared<Running>();
  {
    std::lock_guard lock(mutex_);
    running_[id] = running;
  }
  execute(id, sim, running);
}

void SimulationService::execute(store::Id id, const PreparedSimulation& sim, const std::shared_ptr<Running>& running) {
  try {
    store_.write([&](store::Connection& c) { store::mark_simulation_running(c, id); });
    publish(id, store::SimulationState::running);
    if (sim.trainer) {
      fly_trainer(id, *sim.trainer);
      finished(id);
      return;
    }
    analysis::SimulationInputs inputs = sim.inputs;
    inputs.cancel = &running->cancel;
    const auto history = analysis::simulate(inputs);
    bool by_shutdown = false;
    {
      std::lock_guard lock(mutex_);
      by_shutdown = running->by_shutdown;
    }
    if (history.stopped == analysis::StopReason::cancelled && by_shutdown) {
      store_.write([&](store::Connection& c) { store::requeue_simulation(c, id); });
      publish(id, store::SimulationState::queued, {{"reason", "shutdown"}});
    } else {
      store_history(id, sim, history);
    }
  } catch (const std::exception& e) {
    log_->warn("simulation {} failed: {}", id, e.what());
    try {
      store_.write([&](store::Connection& c) { store::fail_simulation(c, id, e.what()); });
    } catch (const std::exception& e2) {
      log_->error("simulation {}: the failure could not be stored: {}", id, e2.what());
    }
    publish(id, store::SimulationState::failed, {{"error", e.what()}});
  }
  finished(id);
}

void SimulationService::store_history(store::Id id, const PreparedSimulation& sim,
                                      const analysis::TimeHistory& history) {
  const auto rows = rows_of(history);
  // Too short a history to measure (it diverged at once) is no spin, said the same way.
  boost::json::object metrics =
      to_json(rows.size() >= 2 ? metrics_of(rows, sim.recovery_at_s) : analysis::SpinMetrics{});
  add_integration(metrics, history);
  const auto state = history.stopped == analysis::StopReason::cancelled ? store::SimulationState::cancelled
                                                                        : store::SimulationState::completed;
  store_rows(id, rows, metrics, state);
}

void SimulationService::fly_trainer(store::Id id, const TrainerFlightJob& job) {
  std::optional<analysis::SixDofNormalFlight> sixdof;
  if (job.sixdof) sixdof.emplace(*job.sixdof);
  analysis::TrainerContext ctx;
  ctx.parameters = &job.parameters;
  ctx.sixdof = sixdof ? &*sixdof : nullptr;
  const analysis::TrainerFlight flight = analysis::fly_spec(ctx, job.spec, job.seed);
  const auto rows = rows_of(flight);
  boost::json::object metrics =
      to_json(rows.size() >= 2 ? metrics_of(rows, flight.recovery_at_s) : analysis::SpinMetrics{});
  add_trainer_flight(metrics, flight, job.trainer_id, job.seed);
  store_rows(id, rows, metrics, store::SimulationState::completed);
}

void SimulationService::store_rows(store::Id id, const std::vector<HistoryRow>& rows,
                                   const boost::json::object& metrics, store::SimulationState state) {
  const std::string text = json::to_json_text(metrics);
  const auto packed = pack_history(rows);
  store_.write([&](store::Connection& c) {
    store::finish_simulation(c, id, state, text, static_cast<std::int64_t>(rows.size()), packed);
  });
  publish(id, state,
          {{"kind", metrics.at("kind")},
           {"rows", rows.size()},
           {"stopped", metrics.at("stopped")},
           {"outside_s", metrics.at("envelope").at("outside_s")}});
}

void SimulationService::finished(store::Id id) {
  {
    std::lock_guard lock(mutex_);
    running_.erase(id);
  }
  finished_cv_.notify_all();
}

void SimulationService::worker_loop() {
  for (;;) {
    Job job;
    auto running = std::make_shared<Running>();
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      // Registered as it leaves the queue, so that a cancel always finds it.
      running_[job.id] = running;
    }
    execute(job.id, job.sim, running);
  }
}

void SimulationService::publish(store::Id id, store::SimulationState state, const boost::json::object& extra) {
  boost::json::object o{{"id", id}, {"state", store::name(state)}};
  for (const auto& kv : extra) o[kv.key()] = kv.value();
  events_.publish("simulation", json::to_json_text(o));
}

}  // namespace rotary::simulations

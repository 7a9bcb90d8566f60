#pragma once
// 6-DOF simulations as a service: a request is stored and queued, a bounded pool of
// workers integrates it, measures the spin, stores the history and the metrics, and
// each change of state is announced on the event hub ("simulation" events).
#include <spdlog/fwd.h>

#include <boost/json/object.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "analysis/simulation/sixdof.hpp"
#include "analysis/simulation/spin_metrics.hpp"
#include "server/events/event_hub.hpp"
#include "server/simulations/history_codec.hpp"
#include "server/simulations/simulation_request.hpp"
#include "server/store/records.hpp"
#include "server/store/run_enums.hpp"
#include "server/store/store_fwd.hpp"

namespace rotary::simulations {

struct SimulationServiceOptions {
  std::size_t threads = 1;       // workers; a simulation uses one core
  std::size_t max_waiting = 64;  // beyond this many queued, new requests are refused
};

class QueueFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The metrics of a history, with the recovery input where the request put it; none
// (a default SpinMetrics) when the history is too short to measure.
analysis::SpinMetrics metrics_of(const std::vector<HistoryRow>& rows, std::optional<double> recovery_at_s);

class SimulationService {
 public:
  SimulationService(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log,
                    SimulationServiceOptions options = {});
  SimulationService(const SimulationService&) = delete;
  SimulationService& operator=(const SimulationService&) = delete;
  ~SimulationService();

  // How a request kept as text is prepared again at start (recover()): by default
  // prepare_simulation_text; the daemon gives one that knows trainer flights too.
  using Preparer = std::function<PreparedSimulation(store::Connection&, const std::string&)>;
  void set_preparer(Preparer p) { preparer_ = std::move(p); }

  void start();
  // Interrupts the running simulations (within a step) and puts them back in the
  // queue, where those still waiting stay: recover() takes them all up again at the
  // next start, from their beginning. Shutdown does not wait out a 600 s run.
  void stop();

  enum class CancelOutcome { cancelled, stopping, not_active };
  // A queued simulation is taken out of the queue; a running one is stopped within
  // a step and stored as cancelled with its history up to there (this waits up to
  // `wait` for it: stopping when it has not stopped by then; cancelled once it has,
  // though it may have completed on its own just before: its stored state says).
  // not_active: it is not queued or running here.
  CancelOutcome cancel(store::Id id, std::chrono::milliseconds wait = std::chrono::milliseconds(2000));

  // Stores the request and queues it. Throws QueueFull when max_waiting wait already.
  store::Id submit(PreparedSimulation sim, const std::string& request_json, std::optional<store::Id> token_id);
  // At start: what was left queued or running is prepared again and queued; what
  // can no longer be prepared (its aircraft is gone) is failed with the reason.
  std::size_t recover();
  // Runs a stored, queued simulation in the calling thread (tests; the workers' body).
  void run(store::Id id, const PreparedSimulation& sim);

  [[nodiscard]] std::size_t waiting() const;

 private:
  struct Job {
    store::Id id = 0;
    PreparedSimulation sim;
  };
  // A simulation being integrated: its cancel flag, and whether shutdown set it.
  struct Running {
    std::atomic<bool> cancel{false};
    bool by_shutdown = false;  // under mutex_
  };
  void worker_loop();
  void execute(store::Id id, const PreparedSimulation& sim, const std::shared_ptr<Running>& running);
  void store_history(store::Id id, const PreparedSimulation& sim, const analysis::TimeHistory& history);
  void fly_trainer(store::Id id, const TrainerFlightJob& job);
  void store_rows(store::Id id, const std::vector<HistoryRow>& rows, const boost::json::object& metrics,
                  store::SimulationState state);
  void finished(store::Id id);
  void publish(store::Id id, store::SimulationState state, const boost::json::object& extra = {});

  store::Store& store_;
  events::EventHub& events_;
  std::shared_ptr<spdlog::logger> log_;
  SimulationServiceOptions options_;
  Preparer preparer_ = prepare_simulation_text;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  std::map<store::Id, std::shared_ptr<Running>> running_;
  std::condition_variable finished_cv_;  // a simulation left running_
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace rotary::simulations

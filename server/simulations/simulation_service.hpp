#pragma once
// 6-DOF simulations as a service: a request is stored and queued, a bounded pool of
// workers integrates it, measures the spin, stores the history and the metrics, and
// each change of state is announced on the event hub ("simulation" events).
#include <spdlog/fwd.h>

#include <boost/json/object.hpp>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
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

// The metrics of a history, with the recovery input where the request put it.
analysis::SpinMetrics metrics_of(const std::vector<HistoryRow>& rows, std::optional<double> recovery_at_s);

class SimulationService {
 public:
  SimulationService(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log,
                    SimulationServiceOptions options = {});
  SimulationService(const SimulationService&) = delete;
  SimulationService& operator=(const SimulationService&) = delete;
  ~SimulationService();

  void start();
  // Lets the running simulations finish; those still waiting stay queued in the
  // store and are taken up again by recover() at the next start.
  void stop();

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
  void worker_loop();
  void publish(store::Id id, store::SimulationState state, const boost::json::object& extra = {});

  store::Store& store_;
  events::EventHub& events_;
  std::shared_ptr<spdlog::logger> log_;
  SimulationServiceOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace rotary::simulations

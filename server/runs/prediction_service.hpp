#pragma once
// Live steady-spin prediction: after points of a dataset are stored (a run point,
// an import, a re-reduction), the dataset's prediction is computed again for every
// mass case of its aircraft, stored, and announced on the event hub. Changes that
// come faster than predictions are computed are coalesced: a dataset is queued at
// most once, whatever the rate of points.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "analysis/spin_prediction.hpp"
#include "server/events/event_hub.hpp"
#include "server/store/records.hpp"

namespace spdlog {
class logger;
}
namespace rotary::store {
class Store;
class Connection;
}  // namespace rotary::store

namespace rotary::runs {

// The inputs of a dataset's prediction for a mass case, read from the store.
std::optional<analysis::SpinPredictionInputs> prediction_inputs(store::Connection& c, store::Id dataset_id,
                                                                const analysis::MassCase& mass_case);

class PredictionService {
 public:
  PredictionService(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log);
  PredictionService(const PredictionService&) = delete;
  PredictionService& operator=(const PredictionService&) = delete;
  ~PredictionService();

  void start();
  void stop();
  // Never blocks: marks the dataset for the worker.
  void dataset_changed(store::Id dataset_id);
  // Computes and stores now (a prediction asked for before the worker got to it).
  void compute(store::Id dataset_id);

  [[nodiscard]] std::uint64_t computed() const;

 private:
  void loop();

  store::Store& store_;
  events::EventHub& events_;
  std::shared_ptr<spdlog::logger> log_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::set<store::Id> dirty_;
  bool stopping_ = false;
  std::uint64_t computed_ = 0;
  std::thread worker_;
};

}  // namespace rotary::runs

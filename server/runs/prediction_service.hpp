#pragma once
// Live steady-spin prediction: after points of a dataset are stored (a run point,
// an import, a re-reduction), the dataset's prediction is computed again for every
// mass case of its aircraft, announced on the event hub, then stored by a second
// thread (so that the announcement does not wait for a commit). Changes that come
// faster than predictions are computed are coalesced: a dataset is queued at most
// once, and waits to be stored at most once, whatever the rate of points.
#include <spdlog/fwd.h>

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <boost/json/object.hpp>

#include "analysis/prediction/spin_prediction.hpp"
#include "server/events/event_hub.hpp"
#include "server/runs/point_cache.hpp"
#include "server/store/records.hpp"
#include "server/store/store_fwd.hpp"

namespace rotary::runs {

// The inputs of a dataset's prediction for a mass case, read from the store.
std::optional<analysis::SpinPredictionInputs> prediction_inputs(store::Connection& c, store::Id dataset_id,
                                                                const analysis::MassCase& mass_case);

enum class PredictionSource { live, stored };  // computed by this process, or kept by an earlier one

// A dataset's prediction for one mass case as it stands, whichever computed it.
struct CurrentPrediction {
  store::Id dataset_id = 0;
  store::Id mass_case_id = 0;
  analysis::SpinPrediction prediction;
  PredictionSource source = PredictionSource::live;
  std::optional<std::size_t> point_count;  // live: the stored points it was computed from
  std::string computed_at;
};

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
  // Datasets whose latest computation is held in memory (at most 64 once stored).
  [[nodiscard]] std::size_t held() const;

  struct Result {
    store::Id mass_case_id = 0;
    analysis::SpinPrediction prediction;
  };
  struct Computation {
    store::Id dataset_id = 0;
    std::size_t point_count = 0;  // the stored points it was computed from
    std::uint64_t generation = 0;
    std::string computed_at;      // as the stored prediction's
    std::vector<Result> results;  // one per mass case; none: nothing to predict
  };
  // The last computation announced for the dataset in this process (null before
  // one): never older than the stored one, which the keeper writes after the
  // announcement and only for the latest of a burst. A client that heard the event
  // reads this, not a prediction one or two points behind it.
  [[nodiscard]] std::shared_ptr<const Computation> latest(store::Id dataset_id) const;

  // The live computation's prediction for the mass case; else the stored one (kept
  // before rotaryd last started); else computed now (a mass case added since the
  // last point). None when there is nothing to predict from. Every reader of a
  // prediction goes through here, so none lags a computation behind another.
  std::optional<CurrentPrediction> current(store::Id dataset_id, store::Id mass_case_id);

 private:
  Computation predict(store::Id dataset_id);
  void announce(const std::shared_ptr<const Computation>& comp);  // publish, and remember as the latest
  void publish(const Computation& comp);
  void keep(const Computation& comp);  // stores it unless a newer one is stored
  void forget_kept();
  void loop();
  void keep_loop();

  store::Store& store_;
  events::EventHub& events_;
  std::shared_ptr<spdlog::logger> log_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;       // the worker's: datasets changed, or stop
  std::condition_variable keep_cv_;  // the keeper's: something to store, or stop
  std::set<store::Id> dirty_;
  std::map<store::Id, std::shared_ptr<const Computation>> to_keep_;  // computed, announced, not yet stored
  std::map<store::Id, std::shared_ptr<const Computation>> latest_;   // under mutex_
  bool stopping_ = false;
  bool keeper_stopping_ = false;
  std::uint64_t computed_ = 0;

  std::mutex cache_mutex_;  // the cache and the generation count
  DatasetPointCache cache_;
  std::uint64_t generation_ = 0;

  std::mutex keep_mutex_;
  std::map<store::Id, std::uint64_t> kept_generation_;

  std::thread worker_;  // computes and announces
  std::thread keeper_;  // stores, off the path from a point to its announcement
};

// A live computation's prediction for one mass case, as GET …/prediction answers it
// and a `prediction` event carries it in detail: the prediction's JSON plus
// dataset_id, mass_case_id, point_count, computed_at and source "live".
boost::json::object to_json(const PredictionService::Computation& comp, const PredictionService::Result& r);
// The same for a current prediction, live or stored (then without point_count).
boost::json::object to_json(const CurrentPrediction& p);

}  // namespace rotary::runs

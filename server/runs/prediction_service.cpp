#include "server/runs/prediction_service.hpp"

#include <spdlog/spdlog.h>

#include "server/json/json_text.hpp"
#include "server/runs/prediction_json.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"

namespace rotary::runs {

std::optional<analysis::SpinPredictionInputs> prediction_inputs(store::Connection& c, store::Id dataset_id,
                                                                const analysis::MassCase& mass_case) {
  const auto d = store::find_dataset(c, dataset_id);
  if (!d) return std::nullopt;
  const auto aircraft = store::find_aircraft(c, d->aircraft_id);
  if (!aircraft) return std::nullopt;
  analysis::SpinPredictionInputs in;
  in.reference = aircraft->reference;
  in.mass_case = mass_case;
  store::for_each_point(c, dataset_id, [&](const store::StoredPoint& p) { in.points.push_back(p.point); });
  return in;
}

PredictionService::PredictionService(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log)
    : store_(store), events_(events), log_(std::move(log)) {}

PredictionService::~PredictionService() { stop(); }

void PredictionService::start() {
  std::lock_guard lock(mutex_);
  if (worker_.joinable() || stopping_) return;
  worker_ = std::thread([this] { loop(); });
}

void PredictionService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void PredictionService::dataset_changed(store::Id dataset_id) {
  {
    std::lock_guard lock(mutex_);
    dirty_.insert(dataset_id);
  }
  cv_.notify_one();
}

std::uint64_t PredictionService::computed() const {
  std::lock_guard lock(mutex_);
  return computed_;
}

void PredictionService::compute(store::Id dataset_id) {
  struct Result {
    store::Id mass_case_id;
    analysis::SpinPrediction prediction;
  };
  std::vector<Result> results;
  store_.read([&](store::Connection& c) {
    const auto d = store::find_dataset(c, dataset_id);
    if (!d) return;
    for (const auto& mc : store::list_mass_cases(c, d->aircraft_id)) {
      if (auto in = prediction_inputs(c, dataset_id, mc.mass_case)) {
        results.push_back({mc.id, analysis::predict_spins(*in)});
      }
    }
  });
  if (results.empty()) return;
  std::vector<std::string> texts;
  for (const auto& r : results) texts.push_back(json::to_json_text(to_json(r.prediction)));
  store_.write([&](store::Connection& c) {
    for (std::size_t i = 0; i < results.size(); ++i) {
      // The mass case may have been deleted meanwhile: then there is nothing to keep.
      if (!store::find_mass_case(c, results[i].mass_case_id)) continue;
      store::upsert_prediction(c, dataset_id, results[i].mass_case_id,
                               static_cast<std::int64_t>(results[i].prediction.points_used), texts[i]);
    }
  });
  for (const auto& r : results) {
    boost::json::array modes;
    for (const auto& m : r.prediction.modes) modes.push_back(to_json(m));
    events_.publish("prediction", json::to_json_text(boost::json::object{{"dataset_id", dataset_id},
                                                                         {"mass_case_id", r.mass_case_id},
                                                                         {"points_used", r.prediction.points_used},
                                                                         {"modes", std::move(modes)}}));
  }
  std::lock_guard lock(mutex_);
  ++computed_;
}

void PredictionService::loop() {
  for (;;) {
    std::set<store::Id> batch;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !dirty_.empty(); });
      if (stopping_) return;
      batch.swap(dirty_);
    }
    for (const auto id : batch) {
      try {
        compute(id);
      } catch (const std::exception& e) {
        log_->error("prediction of dataset {}: {}", id, e.what());
      }
    }
  }
}

}  // namespace rotary::runs

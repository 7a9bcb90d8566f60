#include "server/runs/prediction_service.hpp"

#include <spdlog/spdlog.h>
#include <algorithm>

#include <boost/json/parse.hpp>

#include "server/json/json_text.hpp"
#include "server/runs/prediction_json.hpp"
#include "server/runs/utc_text.hpp"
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
  keeper_ = std::thread([this] { keep_loop(); });
}

void PredictionService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  // Then the keeper, which stores what the worker left it before it ends.
  {
    std::lock_guard lock(mutex_);
    keeper_stopping_ = true;
  }
  keep_cv_.notify_all();
  if (keeper_.joinable()) keeper_.join();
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

PredictionService::Computation PredictionService::predict(store::Id dataset_id) {
  Computation out;
  out.dataset_id = dataset_id;
  out.computed_at = iso_utc_ms(std::chrono::system_clock::now());
  std::lock_guard lock(cache_mutex_);
  store_.read([&](store::Connection& c) {
    const auto d = store::find_dataset(c, dataset_id);
    if (!d) return;
    const auto mass_cases = store::list_mass_cases(c, d->aircraft_id);
    const auto aircraft = store::find_aircraft(c, d->aircraft_id);
    if (mass_cases.empty() || !aircraft) return;
    const auto* points = cache_.points(c, dataset_id);
    if (points == nullptr) return;
    analysis::SpinPredictionInputs in;
    in.reference = aircraft->reference;
    in.points = *points;
    out.point_count = in.points.size();
    for (const auto& mc : mass_cases) {
      in.mass_case = mc.mass_case;
      out.results.push_back({mc.id, analysis::predict_spins(in)});
    }
  });
  out.generation = ++generation_;  // under cache_mutex_: in the order computed
  return out;
}

namespace {

// What a prediction is of, in its compact event and its whole JSON alike.
boost::json::object identity(store::Id dataset_id, store::Id mass_case_id, std::size_t points_used,
                             std::optional<std::size_t> point_count, const std::string& computed_at,
                             PredictionSource source) {
  boost::json::object o{{"dataset_id", dataset_id}, {"mass_case_id", mass_case_id}, {"points_used", points_used}};
  if (point_count) o["point_count"] = *point_count;
  o["computed_at"] = computed_at;
  o["source"] = source == PredictionSource::live ? "live" : "stored";
  return o;
}

boost::json::object live_identity(const PredictionService::Computation& comp, const PredictionService::Result& r) {
  return identity(comp.dataset_id, r.mass_case_id, r.prediction.points_used, comp.point_count, comp.computed_at,
                  PredictionSource::live);
}

boost::json::object with_identity(const analysis::SpinPrediction& p, boost::json::object id) {
  auto v = to_json(p);
  for (auto& [key, value] : id) v[key] = std::move(value);
  return v;
}

}  // namespace

boost::json::object to_json(const PredictionService::Computation& comp, const PredictionService::Result& r) {
  return with_identity(r.prediction, live_identity(comp, r));
}

boost::json::object to_json(const CurrentPrediction& p) {
  return with_identity(p.prediction, identity(p.dataset_id, p.mass_case_id, p.prediction.points_used, p.point_count,
                                              p.computed_at, p.source));
}

std::optional<CurrentPrediction> PredictionService::current(store::Id dataset_id, store::Id mass_case_id) {
  const auto live = [&]() -> std::optional<CurrentPrediction> {
    const auto comp = latest(dataset_id);
    if (!comp) return std::nullopt;
    for (const auto& r : comp->results) {
      if (r.mass_case_id == mass_case_id) {
        return CurrentPrediction{dataset_id,        mass_case_id,     r.prediction, PredictionSource::live,
                                 comp->point_count, comp->computed_at};
      }
    }
    return std::nullopt;
  };
  if (auto p = live()) return p;
  const auto stored =
      store_.read([&](store::Connection& c) { return store::find_prediction(c, dataset_id, mass_case_id); });
  if (stored) {
    return CurrentPrediction{dataset_id,
                             mass_case_id,
                             prediction_from_json(boost::json::parse(stored->result_json)),
                             PredictionSource::stored,
                             std::nullopt,
                             stored->computed_at};
  }
  compute(dataset_id);
  return live();
}

void PredictionService::publish(const Computation& comp) {
  // The curves only if a subscriber reads them: ~50 kB of JSON per mass case.
  const bool detailed = events_.wants_detail("prediction");
  for (const auto& r : comp.results) {
    auto compact = live_identity(comp, r);
    boost::json::array modes;
    for (const auto& m : r.prediction.modes) modes.push_back(to_json(m));
    compact["modes"] = std::move(modes);
    std::shared_ptr<const std::string> detail;
    if (detailed) detail = std::make_shared<const std::string>(json::to_json_text(to_json(comp, r)));
    // Keyed by what it predicts: a client behind on its queue gets only the newest curves.
    events_.publish("prediction", json::to_json_text(compact), std::move(detail),
                    "prediction " + std::to_string(comp.dataset_id) + " " + std::to_string(r.mass_case_id));
  }
}

void PredictionService::keep(const Computation& comp) {
  std::lock_guard lock(keep_mutex_);
  // A computation kept late must not overwrite a newer one kept before it.
  auto& last = kept_generation_[comp.dataset_id];
  if (comp.generation <= last) return;
  std::vector<std::string> texts;
  for (const auto& r : comp.results) texts.push_back(json::to_json_text(to_json(r.prediction)));
  store_.write([&](store::Connection& c) {
    for (std::size_t i = 0; i < comp.results.size(); ++i) {
      // The mass case may have been deleted meanwhile: then there is nothing to keep.
      if (!store::find_mass_case(c, comp.results[i].mass_case_id)) continue;
      store::upsert_prediction(c, comp.dataset_id, comp.results[i].mass_case_id,
                               static_cast<std::int64_t>(comp.results[i].prediction.points_used), texts[i]);
    }
  });
  last = comp.generation;  // only once stored: a failed write is tried by the next computation
  forget_kept();
}

// The latest computations of datasets no longer being measured are let go once they
// are stored: a reader then gets the stored prediction, which is the same one.
// Without this the process would hold one computation (modes and curves) for every
// dataset it ever predicted — a soak of 2900 runs into datasets of their own grew
// by 2 MB a minute. keep_mutex_ is held.
void PredictionService::forget_kept() {
  constexpr std::size_t max_latest = 64;
  std::lock_guard lock(mutex_);
  if (latest_.size() <= max_latest) return;
  std::vector<std::pair<std::uint64_t, store::Id>> stored;  // oldest first
  for (const auto& [id, comp] : latest_) {
    const auto it = kept_generation_.find(id);
    if (it != kept_generation_.end() && it->second >= comp->generation) stored.emplace_back(comp->generation, id);
  }
  std::sort(stored.begin(), stored.end());
  for (std::size_t i = 0; i < stored.size() && latest_.size() > max_latest / 2; ++i) {
    latest_.erase(stored[i].second);
    kept_generation_.erase(stored[i].second);
  }
}

std::size_t PredictionService::held() const {
  std::lock_guard lock(mutex_);
  return latest_.size();
}

std::shared_ptr<const PredictionService::Computation> PredictionService::latest(store::Id dataset_id) const {
  std::lock_guard lock(mutex_);
  const auto it = latest_.find(dataset_id);
  return it == latest_.end() ? nullptr : it->second;
}

void PredictionService::announce(const std::shared_ptr<const Computation>& comp) {
  {
    std::lock_guard lock(mutex_);
    auto& slot = latest_[comp->dataset_id];
    if (!slot || slot->generation < comp->generation) slot = comp;
  }
  publish(*comp);
}

void PredictionService::compute(store::Id dataset_id) {
  const auto comp = std::make_shared<const Computation>(predict(dataset_id));
  if (comp->results.empty()) return;
  announce(comp);
  keep(*comp);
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
        auto comp = std::make_shared<const Computation>(predict(id));
        if (comp->results.empty()) continue;
        // Announced first: what it is computed from is committed already, and an
        // engineer watching the tunnel should not wait for the prediction's own
        // commit (an fsync queued behind the run's points). The keeper stores it.
        announce(comp);
        {
          std::lock_guard lock(mutex_);
          to_keep_[id] = std::move(comp);  // the latest per dataset: never a growing queue
          ++computed_;
        }
        keep_cv_.notify_one();
      } catch (const std::exception& e) {
        log_->error("prediction of dataset {}: {}", id, e.what());
      }
    }
  }
}

void PredictionService::keep_loop() {
  for (;;) {
    std::map<store::Id, std::shared_ptr<const Computation>> batch;
    bool last = false;
    {
      std::unique_lock lock(mutex_);
      keep_cv_.wait(lock, [&] { return keeper_stopping_ || !to_keep_.empty(); });
      batch.swap(to_keep_);
      last = keeper_stopping_;
    }
    for (const auto& [id, comp] : batch) {
      try {
        keep(*comp);
      } catch (const std::exception& e) {
        log_->error("storing the prediction of dataset {}: {}", id, e.what());
      }
    }
    if (last) return;  // the worker has stopped: nothing comes after this batch
  }
}

}  // namespace rotary::runs

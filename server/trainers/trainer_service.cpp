#include "server/trainers/trainer_service.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "server/json/json_text.hpp"
#include "server/simulations/history_codec.hpp"
#include "server/store/simulation_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/trainer_repository.hpp"
#include "server/trainers/trainer_flight_request.hpp"
#include "server/trainers/trainer_generation.hpp"

namespace rotary::trainers {

TrainerService::TrainerService(store::Store& store, simulations::SimulationService& sims, events::EventHub& events,
                               std::shared_ptr<spdlog::logger> log)
    : store_(store), sims_(sims), events_(events), log_(std::move(log)) {}

TrainerService::~TrainerService() { stop(); }

void TrainerService::start() {
  std::lock_guard lock(mutex_);
  if (worker_.joinable() || stopping_) return;
  worker_ = std::thread([this] { worker_loop(); });
}

void TrainerService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

store::Id TrainerService::submit(store::Id aircraft_id, const boost::json::value& body,
                                 std::optional<store::Id> token_id) {
  GenerationPlan plan = store_.read([&](store::Connection& c) { return plan_generation(c, aircraft_id, body); });
  const std::string text = json::to_json_text(body);
  const store::Id id =
      store_.write([&](store::Connection& c) { return store::insert_trainer_job(c, aircraft_id, text, token_id); });
  {
    std::lock_guard lock(mutex_);
    queue_.push_back({id, std::move(plan)});
  }
  cv_.notify_one();
  publish(id, "queued");
  return id;
}

std::size_t TrainerService::fail_interrupted() {
  std::vector<store::TrainerJobRecord> left;
  store_.read([&](store::Connection& c) {
    for (auto s : {store::TrainerJobState::queued, store::TrainerJobState::running}) {
      for (auto& r : store::trainer_jobs_in_state(c, s)) left.push_back(std::move(r));
    }
  });
  for (const auto& r : left) {
    store_.write([&](store::Connection& c) {
      store::fail_trainer_job(c, r.id, "interrupted: rotaryd stopped before the trainer was generated; ask again");
    });
  }
  return left.size();
}

std::vector<store::Id> TrainerService::submit_flights(store::Id job_id, const GenerationPlan& plan) {
  std::vector<store::Id> ids;
  boost::json::object roles;
  for (const auto& f : plan.flights) {
    ids.push_back(sims_.submit(f.prepared, json::to_json_text(f.request), std::nullopt));
    roles[f.role] = ids.back();
  }
  store_.write([&](store::Connection& c) { store::set_trainer_job_running(c, job_id, json::to_json_text(roles)); });
  publish(job_id, "running", {{"simulations", roles}});
  return ids;
}

// Until every simulation has finished (true), or the service stops (false).
bool TrainerService::wait_for(const std::vector<store::Id>& ids) {
  for (;;) {
    bool done = true;
    store_.read([&](store::Connection& c) {
      for (const auto id : ids) {
        const auto r = store::find_simulation(c, id);
        done = done && r && r->state != store::SimulationState::queued && r->state != store::SimulationState::running;
      }
    });
    if (done) return true;
    std::unique_lock lock(mutex_);
    if (cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return stopping_; })) return false;
  }
}

void TrainerService::run(store::Id job_id, const GenerationPlan& plan) {
  try {
    const auto ids = submit_flights(job_id, plan);
    if (!wait_for(ids)) {
      store_.write([&](store::Connection& c) { store::fail_trainer_job(c, job_id, "interrupted by shutdown"); });
      return;
    }
    std::vector<FlownFlight> flown;
    store_.read([&](store::Connection& c) {
      for (std::size_t i = 0; i < ids.size(); ++i) {
        const auto r = store::find_simulation(c, ids[i]);
        if (r->state != store::SimulationState::completed) {
          throw std::runtime_error("simulation " + std::to_string(ids[i]) + " (" + plan.flights[i].role + ") " +
                                   std::string(store::name(r->state)) + (r->error ? ": " + *r->error : ""));
        }
        auto rows = simulations::unpack_history(store::simulation_history(c, ids[i]), r->history_rows);
        auto metrics = simulations::metrics_of(rows, plan.flights[i].recovery_at_s);
        flown.push_back({&plan.flights[i], ids[i], std::move(rows), std::move(metrics)});
      }
    });
    const auto& sixdof = plan.flights.front().prepared.inputs;
    analysis::SixDofParameters p{
        sixdof.reference, sixdof.mass_case, sixdof.aero, sixdof.filter_time_constant_s, {}, {}};
    const GeneratedTrainer g = build_generated_trainer(plan, flown, p);
    const store::Id trainer_id = store_.write([&](store::Connection& c) {
      const store::Id t = store::insert_trainer(
          c, {g.document.parameters.name, plan.aircraft_id, json::to_json_text(to_json(g.document)),
              json::to_json_text(g.provenance), json::to_json_text(g.card), std::nullopt});
      store::complete_trainer_job(c, job_id, t);
      return t;
    });
    log_->info("trainer job {}: trainer {} generated ({} flights, reproduces the 6-DOF: {})", job_id, trainer_id,
               flown.size(), g.reproduces);
    publish(job_id, "completed", {{"trainer_id", trainer_id}, {"reproduces", g.reproduces}});
  } catch (const std::exception& e) {
    log_->warn("trainer job {} failed: {}", job_id, e.what());
    store_.write([&](store::Connection& c) { store::fail_trainer_job(c, job_id, e.what()); });
    publish(job_id, "failed", {{"error", e.what()}});
  }
}

void TrainerService::worker_loop() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    run(job.id, job.plan);
  }
}

void TrainerService::publish(store::Id id, std::string_view state, const boost::json::object& extra) {
  boost::json::object o{{"id", id}, {"state", state}};
  for (const auto& kv : extra) o[kv.key()] = kv.value();
  events_.publish("trainer_job", json::to_json_text(o));
}

}  // namespace rotary::trainers

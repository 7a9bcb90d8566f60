#pragma once
// Generating trainers as a service (issue 16): a request is planned and checked
// (422 naming the field), stored as a trainer job and queued; one worker submits the
// job's 6-DOF flights to the simulation service (the same workers and histories as
// any simulation), waits for them, fits and checks the trainer, and stores it with
// its provenance and card. Each change of a job's state is a "trainer_job" event.
#include <spdlog/fwd.h>

#include <boost/json/value.hpp>

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "server/events/event_hub.hpp"
#include "server/simulations/simulation_service.hpp"
#include "server/store/records.hpp"
#include "server/store/store_fwd.hpp"
#include "server/trainers/generation_plan.hpp"

namespace rotary::trainers {

class TrainerService {
 public:
  TrainerService(store::Store& store, simulations::SimulationService& sims, events::EventHub& events,
                 std::shared_ptr<spdlog::logger> log);
  TrainerService(const TrainerService&) = delete;
  TrainerService& operator=(const TrainerService&) = delete;
  ~TrainerService();

  void start();
  void stop();  // a job in progress is failed as interrupted (its simulations stay)

  // Plans (throws json::FieldError), stores and queues; the job's id.
  store::Id submit(store::Id aircraft_id, const boost::json::value& body, std::optional<store::Id> token_id);
  // At start: jobs left queued or running are failed (their plan is re-made on a new request).
  std::size_t fail_interrupted();
  // Runs one stored, planned job in the calling thread (tests; the worker's body).
  void run(store::Id job_id, const GenerationPlan& plan);

 private:
  struct Job {
    store::Id id = 0;
    GenerationPlan plan;
  };
  void worker_loop();
  std::vector<store::Id> submit_flights(store::Id job_id, const GenerationPlan& plan);
  bool wait_for(const std::vector<store::Id>& ids);
  void publish(store::Id id, std::string_view state, const boost::json::object& extra = {});

  store::Store& store_;
  simulations::SimulationService& sims_;
  events::EventHub& events_;
  std::shared_ptr<spdlog::logger> log_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace rotary::trainers

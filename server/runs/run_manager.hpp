#pragma once
// The owner of runs: one run at a time per rig, the others queued; the in-process
// simulated rig (streamed through the very decoder and reduction path a TCP rig
// uses); external rigs that connect and stream; abort, resume and re-reduction;
// recovery after a crash. Every state change and every stored point is announced
// on the event hub.
#include <spdlog/fwd.h>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "acquisition/run_spec.hpp"
#include "server/events/event_hub.hpp"
#include "server/runs/ingest_session.hpp"
#include "server/store/records.hpp"
#include "server/store/run_repository.hpp"
#include "server/store/store_fwd.hpp"

namespace rotary::runs {

struct RunManagerOptions {
  bool keep_raw = true;
  int raw_retention_days = 0;  // 0: raw blocks are kept for ever
  std::chrono::milliseconds abort_wait{10'000};
  // Called after points of a dataset were stored or reduced again (live prediction).
  std::function<void(store::Id dataset_id)> dataset_changed;
};

// The kind of run a spec asks for (its points are all wind-on or all tare).
store::RunKind run_kind_of(const acquisition::RunSpec& spec);

// Stores a queued run for the spec (the API has validated it), with the dataset of
// its configuration and controls for a wind-on run; the caller then calls queued().
store::Id insert_queued_run(store::Connection& c, const acquisition::RunSpec& spec, std::optional<store::Id> token_id);

// The rig, created on first use with the simulated rig's balance calibration (an
// operator replaces it with the real one: PUT /api/v1/rigs/{id}/calibration).
store::RigRecord ensure_rig(store::Connection& c, const std::string& rig);

// A request that the run's state does not allow (the API answers 409).
class RunStateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunManager final : public PointSink {
 public:
  RunManager(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log,
             RunManagerOptions options = {});
  RunManager(const RunManager&) = delete;
  RunManager& operator=(const RunManager&) = delete;
  ~RunManager() override;

  // Marks runs left running by a previous daemon as interrupted and starts the queues.
  void start();
  // Stops every rig; runs in progress become interrupted (resumable).
  void stop();

  // After a run was queued (inserted by the caller, in its own transaction).
  void queued(const std::string& rig);
  // Aborts a queued or running run; waits for the rig to stop. Returns the record.
  store::RunRecord abort(store::Id run_id, const store::AuditEntry& audit);
  // Queues an aborted, interrupted or failed run again, to carry on from its first
  // unfinished point.
  store::RunRecord resume(store::Id run_id, const store::AuditEntry& audit);
  RereductionSummary reduce_again(store::Id run_id, const store::AuditEntry& audit);

  // The point being measured, for a running run.
  [[nodiscard]] std::optional<acquisition::PointBegin> current_point(store::Id run_id) const;

  // PointSink, for every rig connection (TCP or in-process).
  Admission admit(const std::string& rig_id, const acquisition::PointBegin& begin) override;
  acquisition::Ack complete(const std::string& rig_id, CompletedPoint&& point) override;

  void publish_run(const store::RunRecord& r);

 private:
  struct ActiveRun;
  struct Rig;
  void rig_loop(Rig& rig);
  void execute(Rig& rig, const store::RunRecord& run);
  void stream_simulated(ActiveRun& active);
  void wait_external(ActiveRun& active);
  std::shared_ptr<ActiveRun> active_run(store::Id run_id) const;
  // Active and not merely finishing (its final state already stored).
  [[nodiscard]] bool still_running(store::Id run_id) const;
  void finish(ActiveRun& active, store::RunState state, const std::string& message);
  void prune_raw();

  store::Store& store_;
  events::EventHub& events_;
  std::shared_ptr<spdlog::logger> log_;
  RunManagerOptions options_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool stopping_ = false;
  std::map<std::string, std::unique_ptr<Rig>> rigs_;
  std::map<store::Id, std::shared_ptr<ActiveRun>> active_;
};

}  // namespace rotary::runs

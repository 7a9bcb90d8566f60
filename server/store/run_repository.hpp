#pragma once
// Runs, their reduced points, the raw stream kept per point, and the rigs with their
// balance calibrations. Functions run inside the caller's transaction.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/run_enums.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

using Six = std::array<double, 6>;

struct RunRecord {
  Id id = 0;
  Id configuration_id = 0;
  Id aircraft_id = 0;
  RunKind kind = RunKind::wind_on;
  RunState state = RunState::queued;
  RunSource source = RunSource::simulated;
  std::string rig;
  analysis::ControlSetting controls;
  std::string spec_json;
  std::int64_t points_total = 0;
  std::int64_t points_done = 0;
  std::optional<Id> dataset_id;
  std::optional<Id> token_id;
  std::string message;
  std::string created_at;
  std::optional<std::string> started_at;
  std::optional<std::string> finished_at;
};

struct NewRun {
  Id configuration_id = 0;
  RunKind kind = RunKind::wind_on;
  RunSource source = RunSource::simulated;
  std::string rig;
  analysis::ControlSetting controls;
  std::string spec_json;
  std::int64_t points_total = 0;
  std::optional<Id> dataset_id;
  std::optional<Id> token_id;
};

Id insert_run(Connection& c, const NewRun& run);
std::optional<RunRecord> find_run(Connection& c, Id id);
// Newest first; `state` filters when given.
std::vector<RunRecord> list_runs(Connection& c, std::optional<RunState> state, std::int64_t limit);
// The oldest queued run of each rig.
std::vector<RunRecord> queued_runs(Connection& c);
std::optional<RunRecord> next_queued_run(Connection& c, const std::string& rig);
// Sets the state and message; `started`/`finished` stamp the time (finished clears
// it when false, for a run that is resumed).
void set_run_state(Connection& c, Id id, RunState state, const std::string& message, bool stamp_started, bool finished);
// Runs left `running` by a daemon that died: they become `interrupted`. Returns their ids.
std::vector<Id> interrupt_running_runs(Connection& c);

struct RunPointRecord {
  Id id = 0;
  Id run_id = 0;
  std::int64_t seq = 0;
  RunPointKind kind = RunPointKind::zero;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_b_2v = 0.0;
  double omega_rad_s = 0.0;
  std::uint32_t flags = 0;
  std::int64_t slices = 0;
  std::int64_t samples = 0;
  double q_pa = 0.0;
  double velocity_m_s = 0.0;
  Six bridges{};
  Six loads{};
  Six load_uncertainty{};
  std::optional<Id> test_point_id;
  std::string stored_at;
  // The middle of its window, seconds since the run started on the rig's clock.
  std::optional<double> t_run_s;
};

// Inserts the point and advances the run's points_done to seq + 1.
Id insert_run_point(Connection& c, const RunPointRecord& p);
void update_run_point(Connection& c, Id run_point_id, std::uint32_t flags, const Six& loads, const Six& uncertainty);
void link_test_point(Connection& c, Id run_point_id, Id test_point_id);
std::optional<RunPointRecord> find_run_point(Connection& c, Id run_id, std::int64_t seq);
std::vector<RunPointRecord> list_run_points(Connection& c, Id run_id);

// The rotating tares of a configuration: tare points of its tare runs.
std::vector<RunPointRecord> tare_points(Connection& c, Id configuration_id);

struct RawBlockView {
  std::uint32_t block = 0;
  double t0_s = 0.0;
  std::span<const float> samples;  // count × 8 floats
};
void insert_raw_block(Connection& c, Id run_point_id, const RawBlockView& b);
void insert_raw_tunnel(Connection& c, Id run_point_id, std::span<const double> records);  // × 5
// Visits the raw blocks of a point in block order; false if the point has none kept.
bool for_each_raw_block(Connection& c, Id run_point_id, const std::function<void(const RawBlockView&)>& fn);
std::vector<double> raw_tunnel(Connection& c, Id run_point_id);
// Drops the raw blocks of runs finished before `cutoff` (ISO time); returns blocks dropped.
std::int64_t prune_raw_blocks(Connection& c, const std::string& cutoff_iso);

struct RigRecord {
  std::string id;
  std::string calibration_json;
  double saturation_mv_v = 0.0;
  std::string updated_at;
  std::optional<std::string> secret_set_at;  // set once the rig is registered (has a secret)
};
// The rig, created with the given calibration on first use.
RigRecord get_or_create_rig(Connection& c, const std::string& id, const std::string& calibration_json,
                            double saturation_mv_v);
std::optional<RigRecord> find_rig(Connection& c, const std::string& id);
std::vector<RigRecord> list_rigs(Connection& c);
void update_rig(Connection& c, const std::string& id, const std::string& calibration_json, double saturation_mv_v);
// A rig's secret, as its stored key (hex, rig_auth.hpp); replaces any before.
void set_rig_stored_key(Connection& c, const std::string& id, const std::string& stored_key_hex);
std::optional<std::string> rig_stored_key(Connection& c, const std::string& id);

}  // namespace rotary::store

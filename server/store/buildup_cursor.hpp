#pragma once
// The points of every configuration of an aircraft walked condition by condition
// (control setting, α, β, Ω̄), so that a build-up export holds one condition at a
// time, whatever the size of the campaign.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"
#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

// Points are one condition when α and β agree to the nearest 0.01° and Ω̄ to the
// nearest 0.0001: set points within half a step of each other match, and no two set
// points a test matrix would hold apart are taken as one.
inline constexpr double alpha_beta_steps_per_deg = 100.0;
inline constexpr double omega_steps_per_unit = 10000.0;

struct BuildupFilter {
  Id aircraft_id = 0;
  std::optional<double> de_deg;  // only datasets at this elevator setting
  std::optional<double> da_deg;
  std::optional<double> dr_deg;
  std::vector<Id> configurations;  // only these; empty: all of the aircraft's
};

struct BuildupCondition {
  analysis::ControlSetting controls;
  double alpha_deg = 0.0;  // the condition on the matching grid (a step multiple)
  double beta_deg = 0.0;
  double omega_b_2v = 0.0;
  struct Member {
    Id configuration_id = 0;
    std::vector<analysis::TestPoint> points;  // repeats at this condition
    std::uint32_t flags = 0;                  // any point's reduction flags
  };
  std::vector<Member> members;  // by configuration id
};

// Which configurations have points at a control setting: an export compares those.
struct ControlParticipants {
  analysis::ControlSetting controls;
  std::vector<Id> configuration_ids;  // ascending
};
std::vector<ControlParticipants> buildup_participants(Connection& c, const BuildupFilter& f);

class BuildupCursor {
 public:
  // Keeps `conn` (a reader of its own) for as long as the cursor lives: the walk
  // reads one snapshot of the database from first condition to last.
  BuildupCursor(std::unique_ptr<Connection> conn, const BuildupFilter& f);
  BuildupCursor(const BuildupCursor&) = delete;
  BuildupCursor& operator=(const BuildupCursor&) = delete;
  ~BuildupCursor();

  // The next condition, or false after the last.
  bool next(BuildupCondition& out);

 private:
  struct Entry;
  bool read_entry(Entry& r);

  std::unique_ptr<Connection> conn_;
  Statement st_;
  std::unique_ptr<Entry> pending_;  // read ahead: the first row of the next condition
  bool done_ = false;
};

}  // namespace rotary::store

#pragma once
// A simulation's record of the aerodynamic data it left (issue 14): fed the flow
// state at every integration step, it keeps when each table's range was first left,
// for how long the motion was outside it and how far it went.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/aero/aero_envelope.hpp"

namespace rotary::analysis {

// One axis (or control hull) of one table that the motion left.
struct EnvelopeExcursion {
  std::string table;
  std::string variable;  // a flow variable's name, or control_hull_variable
  double lo = 0.0;       // the tested range ([0, 0] for a hull: degrees from it)
  double hi = 0.0;
  double first_exit_s = 0.0;
  double outside_s = 0.0;
  double worst = 0.0;  // the value furthest beyond the range
};

struct EnvelopeSummary {
  std::vector<std::string> tables;  // bit i of a row's outside mask is tables[i]
  double outside_s = 0.0;           // outside at least one table
  std::optional<double> first_exit_s;
  std::vector<EnvelopeExcursion> excursions;  // by first exit, then table order
};

class EnvelopeTracker {
 public:
  explicit EnvelopeTracker(std::vector<TableEnvelope> tables);

  // The state at t_s; each state counts for the time until the next one (a left
  // Riemann sum over the integration steps). Returns the outside mask.
  std::uint32_t observe(const FlowState& s, double t_s);
  // The first table and axis found outside at the last observation, if any.
  [[nodiscard]] std::optional<EnvelopeExcursion> last_exit() const;
  [[nodiscard]] EnvelopeSummary summary() const;

 private:
  struct Track {
    std::optional<double> first_exit_s;
    double outside_s = 0.0;
    double worst = 0.0;
    double worst_excess = 0.0;  // how far beyond the range `worst` is
  };
  [[nodiscard]] EnvelopeExcursion excursion(std::size_t table, std::size_t axis, const Track& tr) const;
  Track& track(std::size_t table, std::size_t axis);

  EnvelopeCheck check_;
  std::vector<std::size_t> first_track_;  // per table: its axes' tracks start here
  std::vector<Track> tracks_;             // per table, its axes then its hull
  std::vector<AxisExcess> excess_;        // the last observation's
  std::optional<double> last_t_s_;
  double total_outside_s_ = 0.0;
  std::optional<double> first_exit_s_;
};

}  // namespace rotary::analysis

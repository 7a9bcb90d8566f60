#pragma once
// Where an aerodynamic model's data end (issue 14). A table is tested over a range
// of each of its axes; beyond it GridTable holds the edge value, which keeps a
// simulation finite but makes everything it computes there a guess. Every model
// declares its tables' ranges so that a simulation can say, step by step, which
// data it has left and by how much.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/aero/control_interpolation.hpp"
#include "analysis/aero/flow_state.hpp"

namespace rotary::analysis {

enum class FlowVariable { alpha_deg, beta_deg, omega_b_2v, de_deg, da_deg, dr_deg, stab_deg, p_hat, q_hat, r_hat };

double flow_value(const FlowState& s, FlowVariable v);
std::string_view flow_variable_name(FlowVariable v);  // "alpha_deg", "p_hat", …
std::optional<FlowVariable> flow_variable_from_name(std::string_view text);

struct AxisRange {
  FlowVariable variable = FlowVariable::alpha_deg;
  double lo = 0.0;
  double hi = 0.0;
};

// One table's tested envelope: a box over its axes and, for a model blended between
// tested control settings, the hull of those settings (a setting off the hull is
// what no dataset tested, whatever each control's own range).
struct TableEnvelope {
  std::string table;  // "static", "rotary", "pitch rate (forced oscillation)", …
  std::vector<AxisRange> axes;
  std::optional<ControlInterpolation> control_hull;
};

// The name an excursion from a control hull is reported under, in place of a
// flow variable; its range is [0, 0] and its values are degrees from the hull.
inline constexpr std::string_view control_hull_variable = "controls";

// At most this many tables: a row's outside mask is a 32-bit set, one bit a table.
inline constexpr std::size_t max_envelope_tables = 32;

// How far outside one axis (or hull) of one table a flow state is.
struct AxisExcess {
  std::size_t table = 0;  // index into the envelope
  std::size_t axis = 0;   // index into that table's axes; axes.size() for the hull
  double value = 0.0;     // the variable's value (degrees from the hull for the hull)
};

// The envelope compiled for a check per integration step: a flat list of bounds.
class EnvelopeCheck {
 public:
  EnvelopeCheck() = default;
  // Throws std::invalid_argument for more than max_envelope_tables tables or a
  // range with lo > hi.
  explicit EnvelopeCheck(std::vector<TableEnvelope> tables);

  [[nodiscard]] const std::vector<TableEnvelope>& tables() const { return tables_; }
  // Bit i set: the state is outside tables()[i]. `excess` (cleared first) gets
  // every axis it is outside of.
  std::uint32_t outside(const FlowState& s, std::vector<AxisExcess>& excess) const;

 private:
  struct Bound {
    std::size_t table;
    std::size_t axis;
    FlowVariable variable;
    double lo;
    double hi;
  };
  std::vector<TableEnvelope> tables_;
  std::vector<Bound> bounds_;
  // The controls change with the schedule only, mostly held: the last setting's
  // distance from each hull is kept (a check belongs to one simulation's thread).
  mutable ControlSetting hull_controls_{};
  mutable std::vector<double> hull_distance_deg_;
  mutable bool hull_cached_ = false;
};

}  // namespace rotary::analysis

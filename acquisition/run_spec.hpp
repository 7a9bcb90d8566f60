#pragma once
// A run as the operator asks for it, and what the rig needs to carry it out. Shared
// by rotaryd (which stores and runs it) and rotary-rig-sim (which fetches it over
// HTTP and streams it), so that both build the very same rig plan.
#include <boost/json/object.hpp>
#include <boost/json/value.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "acquisition/balance.hpp"
#include "acquisition/rig_simulator.hpp"
#include "analysis/aero/aero_model.hpp"

namespace rotary::acquisition {

struct TruthSpec {
  enum class Kind { gtm_t2, analytic, dataset };
  Kind kind = Kind::gtm_t2;
  std::string model = "gtm-t2";  // gtm-t2 or trainer
  std::int64_t dataset_id = 0;   // Kind::dataset
};

struct RunSpec {
  std::int64_t configuration_id = 0;
  PointKind kind = PointKind::wind_on;  // wind_on or tare
  analysis::ControlSetting controls;
  // The test matrix: every combination, α slowest and Ω̄ fastest, as a tunnel works.
  std::vector<double> alpha_deg;
  std::vector<double> beta_deg;
  std::vector<double> omega_b_2v;
  std::uint32_t revolutions = 10;
  double sample_rate_hz = 1000.0;
  double velocity_m_s = 25.0;
  bool external = false;  // source: simulated (in rotaryd) or external (a rig over TCP)
  std::string rig = "sim-1";
  std::uint64_t seed = 1;
  TruthSpec truth;
  bool fast = false;  // pace: as fast as possible instead of real time
  // A closing zero point after the matrix; runs stored before it existed have none.
  bool closing_zero = true;
};

std::vector<SetPoint> matrix_points(const RunSpec& spec);
inline std::size_t matrix_point_count(const RunSpec& spec) {
  return spec.alpha_deg.size() * spec.beta_deg.size() * spec.omega_b_2v.size();
}
// Points of the run including the zero point and, when it has one, the closing zero.
inline std::size_t run_point_count(const RunSpec& spec) {
  return matrix_point_count(spec) + (spec.closing_zero ? 2 : 1);
}
// Whether point `index` of the run is its closing zero (after the matrix).
inline bool is_closing_zero(const RunSpec& spec, std::size_t index) {
  return spec.closing_zero && index == matrix_point_count(spec) + 1;
}

// The stored form (trusted input: the API validated it before it was stored).
boost::json::object to_json(const RunSpec& spec);
RunSpec run_spec_from_json(const boost::json::value& v);

// The rig of a run: its characteristics come from the run's seed, so the same run
// streams the same bytes from rotaryd's own rig and from rotary-rig-sim.
RigCharacteristics rig_for(const RunSpec& spec);
RunPlan plan_for(std::int64_t run_id, const RunSpec& spec, const ModelGeometry& model, analysis::AeroModelPtr truth);

// Model-scale geometry as JSON ({"span_m", "area_m2", "chord_m", "mrc_x_frac_chord",
// "balance_centre_m": [x,y,z], "mass_kg", "cg_m": [x,y,z], "inertia_kg_m2":
// {"ixx","iyy","izz","ixz"}}).
boost::json::object to_json(const ModelGeometry& g);
ModelGeometry model_geometry_from_json(const boost::json::value& v);

// Truth models. The GTM T2 is built once, from the embedded database.
analysis::AeroModelPtr gtm_t2_truth();
analysis::AeroModelPtr analytic_truth(const std::vector<std::string>& components);
// A stored dataset as truth: its points must fill an α × β × Ω̄ grid (it is then
// interpolated like any table); controls are those the dataset was measured at.
analysis::AeroModelPtr grid_truth(const std::vector<analysis::TestPoint>& points);

// The truth a wind-on run measures (none for a tare run): the GTM T2, the analytic
// aircraft with the configuration's components, or a stored dataset's points
// (fetched only when needed).
analysis::AeroModelPtr truth_for(const RunSpec& spec, const std::vector<std::string>& components,
                                 const std::function<std::vector<analysis::TestPoint>()>& dataset_points);

// Balance calibration as JSON ({"interactions": 6×6, "second_order": 6×6}).
boost::json::object to_json(const BalanceCalibration& c);
BalanceCalibration calibration_from_json(const boost::json::value& v);

}  // namespace rotary::acquisition

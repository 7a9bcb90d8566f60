#pragma once
// The simulated rotary-balance rig: for a run plan it produces, point by point, the
// frames a real rig would send — bridge outputs of the balance under the model's
// aerodynamic, weight and inertial loads, with zero offsets, drift, white noise,
// once-per-revolution vibration, flow unsteadiness, tunnel-speed fluctuations and a
// saturation limit. Deterministic: the same seeds give the same bytes, and point i
// is the same whether the run starts at it or reaches it (resume).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "acquisition/balance.hpp"
#include "acquisition/protocol.hpp"
#include "analysis/aero/aero_model.hpp"

namespace rotary::acquisition {

// What varies from one rig (balance, electronics) to another.
struct RigCharacteristics {
  BalanceCalibration balance = default_balance_calibration();
  double white_noise_mv_v = 2e-4;           // per sample, rms
  double vibration_mv_v = 4e-3;             // once-per-revolution amplitude at the reference rate
  double vibration_reference_rad_s = 10.0;  // the amplitude grows with Ω²
  double drift_mv_v_per_s = 2e-7;           // slow drift of each bridge's zero: 0.04 % of full scale per hour
  double zero_offset_mv_v = 0.05;           // spread of the bridges' zero offsets
  double saturation_mv_v = 2.5;             // bridge outputs clip here
  double q_fluctuation = 0.003;             // tunnel dynamic pressure, relative rms
  double q_correlation_s = 0.5;
  double unsteady_force = 0.003;           // flow unsteadiness of CX, CY, CZ, rms (attached flow)
  double unsteady_moment = 0.001;          // of Cl, Cm, Cn
  double unsteady_separated_factor = 4.0;  // how much rougher it is once the wing has stalled
  double unsteady_correlation_s = 0.02;
  std::uint64_t seed = 1;  // fixes zero offsets, drift directions, vibration phases
};

struct SetPoint {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_b_2v = 0.0;
};

struct RunPlan {
  std::uint64_t run_id = 0;
  PointKind kind = PointKind::wind_on;  // wind_on or tare; point 0 is always the zero point
  analysis::ControlSetting controls;
  std::vector<SetPoint> points;
  std::uint32_t revolutions = 10;
  double sample_rate_hz = 1000.0;
  double velocity_m_s = 25.0;  // wind on; for a tare run, that of the wind-on runs it serves
  double density_kg_m3 = 1.225;
  double temperature_k = 288.15;
  double static_window_s = 2.0;  // a point at Ω̄ = 0 averages this long
  double spin_up_s = 1.5;        // arm acceleration and settling before each window
  double settle_s = 0.5;
  ModelGeometry model;
  analysis::AeroModelPtr truth;  // wind-on runs
  std::uint64_t seed = 1;
  bool closing_zero = true;  // a second zero point after the matrix (point n + 1)
};

// The arm rate of a set point: Ω = 2VΩ̄/b with the model's span.
double arm_rate_rad_s(const RunPlan& plan, const SetPoint& p);
// Seconds of samples point `index` holds (the zero points, 1 s): what the rig sends.
double window_s(const RunPlan& plan, std::size_t index);
// The bytes a run's raw sample blocks take in the database: 32 per sample (eight
// float32) and a little per block and point. For refusing a run the disk cannot hold.
std::uint64_t raw_bytes_estimate(const RunPlan& plan);

class RigSimulator {
 public:
  RigSimulator(RigCharacteristics rig, RunPlan plan);

  // With the zero point, and the closing zero when the plan has one.
  [[nodiscard]] std::size_t point_count() const { return plan_.points.size() + (plan_.closing_zero ? 2 : 1); }
  [[nodiscard]] bool is_zero(std::size_t index) const { return index == 0 || index > plan_.points.size(); }
  [[nodiscard]] const RunPlan& plan() const { return plan_; }
  [[nodiscard]] PointBegin point_begin(std::size_t index) const;
  // Seconds the point occupies the tunnel: spin-up, settling and the window.
  [[nodiscard]] double point_duration_s(std::size_t index) const;
  [[nodiscard]] double window_s(std::size_t index) const;

  // Emits point `index` as frames in time order: begin, tunnel records and sample
  // blocks, end. Before each frame, `wait(t)` gets the frame's time in seconds from
  // the start of the point (for pacing); returning false abandons the point.
  using Emit = std::function<void(const Frame&)>;
  using Wait = std::function<bool(double t_s)>;
  bool stream_point(std::size_t index, const Emit& emit, const Wait& wait) const;

 private:
  RigCharacteristics rig_;
  RunPlan plan_;
  Vector6 zero_offsets_;
  Vector6 drift_rates_;
  Vector6 vibration_phases_;
  std::vector<double> point_start_s_;  // nominal time of each point from the run start
};

}  // namespace rotary::acquisition

#pragma once
// Large-angle nonlinear 6-DOF time histories (issue 5; docs/DESIGN.md "Six-degree-of-
// freedom time histories"): SimulationInputs → simulate → TimeHistory, integrated
// with Boost.Odeint. The equations of motion are in sixdof_dynamics.hpp.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "analysis/prediction/spin_prediction.hpp"
#include "analysis/simulation/envelope_tracker.hpp"
#include "analysis/simulation/sixdof_dynamics.hpp"

namespace rotary::analysis {

// Where the motion starts. Attitude by 3-2-1 Euler angles (ψ, then θ, then φ);
// velocity as airspeed, α and β; the filtered wind-axis rate starts at ω·V/|V|
// (the filter in steady state) unless given.
struct InitialState {
  double north_m = 0.0;
  double east_m = 0.0;
  double altitude_m = 0.0;
  double velocity_m_s = 0.0;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double phi_deg = 0.0;
  double theta_deg = 0.0;
  double psi_deg = 0.0;
  double p_rad_s = 0.0;
  double q_rad_s = 0.0;
  double r_rad_s = 0.0;
  std::optional<double> omega_filtered_rad_s;
};

// On a predicted steady spin: the mode's α, β and V, the velocity straight down
// (the spin radius is left to develop: the start has σ = 0, where the mode has its
// small σ), body rates Ω·V/|V| with Ω = 2VΩ̄/b, the filter at Ω; heading ψ.
InitialState initial_state_on_mode(const SpinMode& mode, const ReferenceGeometry& reference, double altitude_m,
                                   double psi_deg = 0.0);

// What the run does when the motion leaves the aerodynamic data (issue 14).
enum class OutsideData {
  continue_flagged,  // fly on, every row and the summary saying which tables are left
  stop,              // end at the first exit
};

// Why a history ends where it does.
enum class StopReason { duration, diverged, outside_data, ground, cancelled };
std::string_view stop_reason_name(StopReason r);

enum class Stepper {
  rk4,     // classical Runge–Kutta, fixed step (real-time-like runs, benchmarks)
  dopri5,  // Dormand–Prince 5(4) with error control and dense output
};

struct SimulationInputs {
  ReferenceGeometry reference;
  MassCase mass_case;  // altitude_m here is not used: the initial state has its own
  AeroModelPtr aero;
  double filter_time_constant_s = 0.5;
  InitialState initial;
  ControlSchedule controls;
  double duration_s = 30.0;
  double step_s = 1.0 / 120.0;      // RK4 only (dopri5 chooses its own steps)
  double output_interval_s = 0.05;  // a multiple of step_s for RK4 (rounded to one)
  Stepper stepper = Stepper::rk4;
  double abs_tolerance = 1e-8;  // dopri5 only
  double rel_tolerance = 1e-8;
  std::optional<double> fixed_density_kg_m3;  // see SixDofParameters
  OutsideData outside_data = OutsideData::continue_flagged;
  // The run ends where the cg reaches this altitude (the last row on it, linear
  // between the steps around it); none: the flat earth and ISA go on below 0.
  std::optional<double> ground_altitude_m;
  // Set by another thread to end the run; read once per step (RK4) or per check
  // (dopri5: every output and at least every 0.05 s). Not owned: it must outlive the call.
  const std::atomic<bool>* cancel = nullptr;
};

struct TimeHistoryRow {
  double t_s = 0.0;
  double north_m = 0.0;
  double east_m = 0.0;
  double altitude_m = 0.0;
  double velocity_m_s = 0.0;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double phi_deg = 0.0;
  double theta_deg = 0.0;
  double psi_deg = 0.0;
  double p_rad_s = 0.0;
  double q_rad_s = 0.0;
  double r_rad_s = 0.0;
  double omega_rad_s = 0.0;           // wind-axis rate ω·V/|V|, unfiltered
  double omega_filtered_rad_s = 0.0;  // the filter state, what the rotary data are read at
  double omega_b_2v = 0.0;            // Ω̄ from the filtered Ω
  ControlSetting controls;
  double load_factor = 0.0;            // −Z_aero / weight, g
  std::array<double, 4> quaternion{};  // body → NED, scalar first, normalised
  double quaternion_norm_error = 0.0;  // |q| − 1 of the integrated state
  std::uint32_t outside_tables = 0;    // bit i: outside TimeHistory::envelope.tables[i]
};

struct TimeHistory {
  std::vector<TimeHistoryRow> rows;
  std::size_t steps = 0;  // RK4: its fixed steps; dopri5: the steps Odeint took
  // Set when the state stopped being finite (a model returning NaN, a divergence):
  // the time of the first bad output; the rows end before it.
  std::optional<double> diverged_at_s;
  StopReason stopped = StopReason::duration;
  // For a stop at the data's edge: the table and variable left, `worst` the value.
  std::optional<EnvelopeExcursion> stopped_outside;
  // Tracked at every RK4 step (dopri5: every output time and at least every 0.05 s).
  EnvelopeSummary envelope;
};

// Throws std::invalid_argument on inputs that cannot be integrated (non-positive
// step, duration or output interval, unusable mass case, no aero model, a start
// below the ground).
TimeHistory simulate(const SimulationInputs& in);

// The integrated state for an initial state (for tests and callers of SixDofSystem).
SixDofState initial_vector(const InitialState& s);

// A state as a history row (Euler angles, α, β, rates, load factor), for callers that
// step a SixDofSystem themselves (the trainer's normal flight).
TimeHistoryRow history_row(const SixDofSystem& sys, const SixDofState& x, double t_s);

}  // namespace rotary::analysis

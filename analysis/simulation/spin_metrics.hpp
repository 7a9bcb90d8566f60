#pragma once
// What seed 001 measures of a spin, from any time history: its phases (entry and
// incipient, developed, recovery) and, per phase, turns, seconds and height per
// turn, α and β, the pitch and roll attitude oscillation, airspeed, and the turns
// and height it took to recover; and whether the spin was steady, oscillatory or
// no spin at all.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rotary::analysis {

// The samples the metrics read, at any (uniform or not) output rate.
struct SpinTrace {
  std::vector<double> t_s;
  std::vector<double> altitude_m;
  std::vector<double> velocity_m_s;  // airspeed
  std::vector<double> alpha_deg;
  std::vector<double> beta_deg;
  std::vector<double> phi_deg;    // roll attitude
  std::vector<double> theta_deg;  // pitch attitude
  std::vector<double> p_rad_s;    // body rates
  std::vector<double> q_rad_s;
  std::vector<double> r_rad_s;
  // 1 where the sample is outside the aerodynamic data (any table); empty when the
  // source declares no envelope (all inside).
  std::vector<std::uint8_t> outside_data;
  // A trainer's cockpit instruments (issue 16), empty when the source has none: the
  // AOA indicator (units), indicated airspeed (kt), the turn needle (−1 … 1).
  std::vector<double> aoa_units;
  std::vector<double> ias_kt;
  std::vector<double> turn_needle;
  std::vector<double> load_factor;  // g; empty when not recorded
};

struct SpinMetricsInputs {
  SpinTrace trace;
  std::optional<double> recovery_start_s;  // the first recovery input, if any
  // A spin is developed while the turn period stays within this fraction of its
  // mean for `developed_min_turns` turns in a row (seed 001: ±10 %, two turns).
  double developed_tolerance = 0.10;
  int developed_min_turns = 2;
  // Recovered when the turn rate in the spin's sense falls below this (deg/s) after
  // the recovery input (a rate that reverses has fallen below it too), inside the
  // aerodynamic data then and for the hold time after.
  double recovered_below_deg_s = 5.0;
  double recovered_hold_s = 1.0;  // … and stays below it this long
  // Steady rather than oscillatory when α varies less than this about its mean.
  double steady_alpha_amplitude_deg = 5.0;
};

struct Oscillation {
  double mean = 0.0;
  double min = 0.0;
  double max = 0.0;
  double amplitude = 0.0;          // half the range
  std::optional<double> period_s;  // mean time between upward crossings of the mean
};

struct PhaseMetrics {
  std::string name;  // "entry", "developed", "recovery"
  double start_s = 0.0;
  double end_s = 0.0;
  double turns = 0.0;  // about the vertical, signed: > 0 to the right
  std::optional<double> seconds_per_turn;
  std::optional<double> height_loss_per_turn_m;
  double height_loss_m = 0.0;
  double mean_turn_rate_deg_s = 0.0;
  // Time outside the aerodynamic data (each sample counting until the next), and
  // whether that is more than half the phase: its figures are then the held table
  // edges' more than the aircraft's.
  double outside_s = 0.0;
  bool beyond_data = false;
  Oscillation alpha_deg, beta_deg, theta_deg, phi_deg, velocity_m_s;
  Oscillation turn_rate_deg_s;  // about the vertical, signed
  // The instruments, where the trace has them.
  std::optional<Oscillation> aoa_units, ias_kt, turn_needle, load_factor;
};

// beyond_data: the developed spin (or, with none, the whole spin before any
// recovery input) is more than half outside the aerodynamic data.
enum class SpinKind { none, steady, oscillatory, beyond_data };
std::string_view spin_kind_name(SpinKind k);

struct SpinMetrics {
  SpinKind kind = SpinKind::none;
  // In time order; only those that happened. Besides entry, developed and recovery:
  // "incipient", the entry after its first roll (from the wings' return to within
  // 10° of level after they were last past inverted, |φ| > 150°), when the entry rolled; "pullout", from the turn's
  // stop to the nose reaching the horizon (θ ≥ 0), when it recovered.
  std::vector<PhaseMetrics> phases;
  std::optional<double> recovered_at_s;
  std::optional<double> turns_to_recover;  // from the recovery input to the end of the turn rate
  std::optional<double> height_to_recover_m;
  std::optional<double> seconds_to_recover;
  std::optional<double> height_to_level_m;  // from the recovery input to θ ≥ 0 after the stop
  double duration_s = 0.0;                  // of the whole trace
  double outside_s = 0.0;                   // of it, outside the aerodynamic data

  [[nodiscard]] const PhaseMetrics* phase(const std::string& name) const;
};

// Throws std::invalid_argument when the trace's columns differ in length, are too
// short (two samples) or their times do not increase.
SpinMetrics spin_metrics(const SpinMetricsInputs& in);

// The turn rate about the earth vertical (rad/s, > 0 turning right seen from above):
// the body rates' component along the local vertical, well defined at any attitude
// (the heading ψ is not, pointing straight down).
double vertical_turn_rate_rad_s(double phi_rad, double theta_rad, double p, double q, double r);

}  // namespace rotary::analysis

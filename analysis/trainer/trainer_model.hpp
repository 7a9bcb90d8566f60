#pragma once
// The spin trainer's model (issue 16; seed 001, "Simulation Method"): simple
// equations drive the displayed state through the phases — normal flight, entry and
// incipient spin, developed spin, recovery — switching on the flight condition, the
// phase and the pilot's controls, with smooth transitions; normal flight before the
// departure and after the turn stops is flown on an aerodynamic model. One call is
// one computer frame: step_trainer(parameters, state, controls, Δt).
//
// The state is a plain struct (no allocation, ≤ 1 KiB, copied freely: a session can
// be frozen or reset by keeping a copy); the same seed and controls give the same
// flight.
#include <array>
#include <cstdint>
#include <string_view>

#include "analysis/trainer/jet_flight_model.hpp"
#include "analysis/trainer/trainer_parameters.hpp"

namespace rotary::analysis {

class SixDofNormalFlight;

// The cockpit controls, as Table A2/A3 state them: stick and rudder as fractions of
// full travel (longitudinal +1 full aft, lateral +1 full right, rudder +1 full right
// pedal), longitudinal trim in degrees (+ nose up, Fig. A1).
struct PilotControls {
  double stick_longitudinal = 0.0;
  double stick_lateral = 0.0;
  double rudder = 0.0;
  double trim_deg = 0.0;
};

// The surfaces the controls give (trim acting as elevator), signs of aircraft.hpp.
ControlSetting surfaces_of(const PilotControls& c, const ControlGearing& g);

enum class TrainerPhase : std::uint8_t { normal, gyration, entry, developed, recovery };
std::string_view trainer_phase_name(TrainerPhase p);

// Table A1's loading: external tanks and the fuel in them.
struct TrainerLoading {
  bool tanks = false;
  double external_fuel_lb = 0.0;
};

// The per-flight random values (seed 001: "the magnitude of variables such as
// recovery attitude, time period of oscillation, etc., are chosen randomly for each
// simulation"), each a fraction in [0, 1) of its parameter's range.
struct FlightDraws {
  double roll_s, entry_s, entry_turns, pitch_up, pitch_down, incipient_amp;
  double seconds_per_turn, turn_rate_amp, theta_mean, theta_amp, theta_period, alpha_mean, alpha_amp, alpha_period,
      ias_mean, ias_amp, ias_period, ias_tau, height_per_turn, phi_period, phi_amp;
  double recovery_turns, final_stage, recovery_theta, recovery_alpha, recovery_ias;
  double gyration_s, gyration_amp, mode_choice;
};

struct TrainerState {
  double t_s = 0.0;
  TrainerPhase phase = TrainerPhase::normal;
  SpinModeKind mode = SpinModeKind::erect_spin;
  std::uint8_t recovery_stage = 0;  // 1 above stage_rate, 2 below
  std::uint8_t last_rule = 0;       // the recovery rule last applied (its index)
  bool uncovered_controls = false;  // the applied combination is one the parameters do not cover
  double ksign = 1.0;               // +1 a spin to the right

  // The displayed state (angles in degrees).
  double phi_deg = 0.0, theta_deg = 0.0, psi_deg = 0.0;
  double alpha_deg = 0.0, beta_deg = 0.0;
  double tas_m_s = 0.0, ias_kt = 0.0;
  double altitude_m = 0.0, north_m = 0.0, east_m = 0.0;
  double turn_rate_deg_s = 0.0;  // about the earth's vertical, + to the right
  double load_factor = 1.0;
  // Body rates derived from the Euler rates of the last frame (rad/s), so that the
  // history reads as any other (the metrics count turns from them).
  double p_rad_s = 0.0, q_rad_s = 0.0, r_rad_s = 0.0;

  // The phase equations' own variables.
  double t0_s = 0.0;       // departure
  double t_star_s = 0.0;   // the first roll completed (Eq. 1)
  double t_dev_s = 0.0;    // the spin developed
  double t_prime_s = 0.0;  // the turn rate reached stage_rate in recovery (Eq. 10)
  double phi0_deg = 0.0;   // roll attitude at departure
  double theta0_deg = 0.0, alpha0_deg = 0.0, ias0_kt = 0.0;
  double roll_angle_deg = 0.0;  // Eq. 1's φ, unwrapped, during the roll
  double phi_amp_deg = 0.0;     // φ_a of Eqs. 3–10
  double theta_amp_deg = 0.0, alpha_amp_deg = 0.0, ias_amp_kt = 0.0;
  double theta_mean_deg = 0.0, alpha_mean_deg = 0.0, ias_mean_kt = 0.0;
  double spin_rate_deg_s = 0.0;       // the developed spin's mean turn rate (this flight's draw)
  double mean_rate_deg_s = 0.0;       // the turn rate's mean now (|ω| without a spiral's hesitation)
  double recovery_rate0_deg_s = 0.0;  // ω at the recovery's start
  double t_r_s = 0.0, t_f_s = 0.0;    // T_r and T_f of Eqs. 7–10
  double n_opt = 0.0;                 // turns of the optimum recovery (this flight's draw)
  double gyration_end_s = 0.0;
  double trim_stick = 0.0;         // the stick the start's 1 g needs at its trim
  double recovery_from_deg = 0.0;  // θ, α and IAS where the recovery began
  double recovery_alpha_from_deg = 0.0, recovery_ias_from_kt = 0.0;
  double stage2_rate0_deg_s = 0.0;  // |ω| as stage 2 began (a spiral's seconds rule)

  FlightDraws draws{};
  std::array<std::uint64_t, 4> rng{};  // xoshiro256** state, seeded per flight

  JetFlightState jet;               // normal flight on the jet model
  std::array<double, 14> sixdof{};  // … or on the 6-DOF (SixDofState)
  bool sixdof_valid = false;
};

// The initial condition of a flight (Table A1's: 150 KIAS, 30 000 ft, wings level).
struct TrainerStart {
  double ias_kt = 150.0;
  double altitude_ft = 30000.0;
  double psi_deg = 0.0;
  double trim_deg = 0.0;  // the trim the start is flown at (for the initial α)
};

// A flight's context: the parameters and, for NormalFlightKind::sixdof, the aircraft's
// 6-DOF (not owned).
struct TrainerContext {
  const TrainerParameters* parameters = nullptr;
  SixDofNormalFlight* sixdof = nullptr;  // stepped with the frame's surfaces
  TrainerLoading loading;
};

// Wings-level 1 g at the start's airspeed and altitude on the normal-flight model,
// the random draws made from `seed`. Throws std::invalid_argument when the model has
// no 1 g flight there (below its stall speed).
TrainerState start_trainer(const TrainerContext& ctx, const TrainerStart& start, std::uint64_t seed);

// One frame of Δt seconds (0 < Δt ≤ 0.1).
void step_trainer(const TrainerContext& ctx, TrainerState& s, const PilotControls& controls, double dt_s);

// For a host simulator that flies normal flight on its own aerodynamic model: its
// state at the end of a frame (angles in degrees, rates in rad/s body axes).
struct HostFlightState {
  double north_m = 0.0, east_m = 0.0, altitude_m = 0.0;
  double tas_m_s = 0.0;
  double alpha_deg = 0.0, beta_deg = 0.0;
  double phi_deg = 0.0, theta_deg = 0.0, psi_deg = 0.0;
  double p_rad_s = 0.0, q_rad_s = 0.0, r_rad_s = 0.0;
  double load_factor = 1.0;
};

// One frame for such a host: in normal flight the trainer takes the host's state as
// its own and checks the departure on it (the host keeps flying until the phase
// leaves normal); in the spin phases `host` is ignored and the phase equations drive
// the state, as step_trainer. When the phase is back to normal after a recovery, the
// host starts its model from the displayed state (position, TAS, α, β, φ, θ, ψ, no
// rates): the hand-over the paper makes to "the aerodynamic model" for the dive.
void step_trainer_hosted(const TrainerContext& ctx, TrainerState& s, const PilotControls& controls,
                         const HostFlightState& host, double dt_s);

// Moves every time a state holds by Δt (the clock, departure, t*, the developed
// spin, t', the gyration's end): a copy kept at the spin entry, shifted to now, is the
// same flight resumed from there without the history's clock going back.
void shift_trainer_time(TrainerState& s, double delta_s);

// The cockpit's readings of a state.
double aoa_units(const InstrumentScaling& k, double alpha_deg);
double turn_needle(const InstrumentScaling& k, double turn_rate_deg_s);  // −1 … +1, pegged at the ends

// What the parameters say the controls do to a spin to the side `ksign`.
const RecoveryRule* recovery_rule(const ModeParameters& m, const PilotControls& c, double ksign);

// Indicated airspeed and true airspeed at an altitude (ISA; IAS = TAS·√(ρ/ρ₀), no
// compressibility: under 3 % below 250 KIAS at the trainers' altitudes).
double tas_of_ias_m_s(double ias_kt, double altitude_m);
double ias_kt_of_tas(double tas_m_s, double altitude_m);

inline constexpr double kt_per_m_s = 1.0 / 0.514444;
inline constexpr double m_per_ft = 0.3048;

}  // namespace rotary::analysis

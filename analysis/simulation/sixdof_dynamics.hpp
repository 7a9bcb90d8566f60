#pragma once
// The equations of motion of the 6-DOF spin simulation (docs/DESIGN.md "Six-degree-of-
// freedom time histories", seed 000 Eqs. 14–16): a rigid body with the full inertia
// tensor over a flat, non-rotating earth (NED), ISA density by altitude, gravity,
// aerodynamics from an AeroModel, no thrust. Pure numerics: a state, its derivative
// and the flight condition derived from it; the integration is in sixdof.hpp.
#include <array>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "analysis/aero/aero_model.hpp"
#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

inline constexpr double standard_gravity_m_s2 = 9.80665;

// δe, δa, δr against time, linear between knots and held beyond the first and last
// (an empty schedule is all zero). Knots must be in increasing time.
struct ControlKnot {
  double t_s = 0.0;
  ControlSetting controls;
};

class ControlSchedule {
 public:
  ControlSchedule() = default;
  explicit ControlSchedule(std::vector<ControlKnot> knots);  // throws std::invalid_argument if unsorted
  static ControlSchedule held(const ControlSetting& c) { return ControlSchedule({{0.0, c}}); }
  [[nodiscard]] ControlSetting at(double t_s) const;
  [[nodiscard]] const std::vector<ControlKnot>& knots() const { return knots_; }

 private:
  std::vector<ControlKnot> knots_;
};

// The integrated state, as Odeint sees it (std::array: a fixed size, no allocation).
using SixDofState = std::array<double, 14>;
namespace sx {
enum : std::size_t {
  north_m = 0,
  east_m,
  down_m,  // altitude is −down_m
  u_m_s,   // velocity of the cg relative to the air (no wind), body axes
  v_m_s,
  w_m_s,
  q0,  // attitude quaternion body → NED, scalar first
  q1,
  q2,
  q3,
  p_rad_s,  // body rates
  q_rad_s,
  r_rad_s,
  omega_filtered_rad_s,  // the low-pass-filtered wind-axis rate Ω of Eqs. 14–16
};
}

struct SixDofParameters {
  ReferenceGeometry reference;
  MassCase mass_case;  // Ixz is the product ∫xz dm: the tensor's off-diagonal is −Ixz
  AeroModelPtr aero;
  double filter_time_constant_s = 0.5;
  ControlSchedule controls;
  // ISA by altitude unless set; a fixed density makes a steady spin an exact
  // equilibrium of the equations (tests) instead of one that drifts as ρ grows.
  std::optional<double> fixed_density_kg_m3;
};

// Everything the derivative and the recorded history need, at one (state, t).
// The flow state goes to the model unclipped; what happens beyond a table's grid
// is the model's policy. GTM's tables (GridTable) hold each coordinate at the
// nearest edge: α above 85° (static) or 90° (rotary) reads the last tested α, |β|
// above 45° and |Ω̄| above 0.5 the edge values, oscillatory rates beyond the forced-
// oscillation amplitudes the edge increments. Nothing is extrapolated, so a motion
// far outside the tested envelope is flown on frozen aerodynamics: the history is
// then qualitative at best.
struct FlightCondition {
  double velocity_m_s = 0.0;
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
  double density_kg_m3 = 0.0;
  double omega_wind_rad_s = 0.0;  // ω·V/|V|, unfiltered
  FlowState flow;                 // what the aero model was asked (Ω̄ from the filtered Ω)
  BodyCoefficients coefficients;  // about the cg
  std::array<double, 3> aero_force_n{};
  std::array<double, 3> aero_moment_n_m{};
  double load_factor = 0.0;  // −Z_aero / weight: what a z accelerometer at the cg reads, in g
};

// The model's coefficients (about the MRC) moved to the cg, as the steady-spin
// predictor moves them (docs/DESIGN.md): Cm_cg = Cm − Δ·CZ, Cn_cg = Cn + Δ·(c̄/b)·CY with
// Δ = x_cg − x_mrc in chord fractions; a shift along x leaves Cl unchanged.
BodyCoefficients coefficients_about_cg(const AeroModel& aero, const FlowState& flow, const ReferenceGeometry& reference,
                                       const MassCase& mass_case);

class SixDofSystem {
 public:
  explicit SixDofSystem(SixDofParameters p);  // throws std::invalid_argument on an unusable mass case
  void operator()(const SixDofState& x, SixDofState& dxdt, double t_s) const;
  [[nodiscard]] FlightCondition condition(const SixDofState& x, double t_s) const;
  // What the aero model is asked at (x, t), without asking it (the envelope check).
  [[nodiscard]] FlowState flow(const SixDofState& x, double t_s) const;
  [[nodiscard]] const SixDofParameters& parameters() const { return p_; }
  // The controls from here on (a trainer steps the system a frame at a time with the
  // pilot's surfaces).
  void set_controls(ControlSchedule controls) { p_.controls = std::move(controls); }
  [[nodiscard]] double density_at(double altitude_m) const;

 private:
  SixDofParameters p_;
  std::array<double, 9> inertia_{};      // row-major, kg m²
  std::array<double, 9> inv_inertia_{};  // its inverse
};

}  // namespace rotary::analysis

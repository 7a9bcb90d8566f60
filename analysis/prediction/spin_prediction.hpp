#pragma once
// Steady-spin prediction from rotary-balance data by the sequential method of
// Bihrle & Barnhart (seed 000, docs/DESIGN.md "Steady-spin prediction"): for each spin
// direction, pitch equilibrium in Ω̄ for each tested α and β, roll equilibrium in β
// for each α, then yaw equilibrium in α along the pitch-and-roll equilibria. Tested
// points are interpolated linearly between neighbours, as the paper's graphical
// method does; nothing is extrapolated beyond the tested grid.
#include <optional>
#include <string>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"

namespace rotary::analysis {

enum class SpinDirection { right, left };  // Ω̄ > 0, Ω̄ < 0
const char* direction_name(SpinDirection d);

struct SpinPredictionInputs {
  std::vector<TestPoint> points;  // one dataset: any order, repeats allowed, grid may be incomplete
  ReferenceGeometry reference;
  MassCase mass_case;
};

// A tested point that brackets a root.
struct BracketPoint {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_b_2v = 0.0;
};

struct SpinMode {
  SpinDirection direction = SpinDirection::right;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_b_2v = 0.0;
  bool stable = false;
  double slope_per_deg = 0.0;  // d(Cn − Cn_i)/dα in the spin's own sense; negative: stable
  double c_lift = 0.0;
  double c_drag = 0.0;
  double velocity_m_s = 0.0;
  double rate_rad_s = 0.0;  // signed, as Ω̄
  double rate_rpm = 0.0;
  double radius_m = 0.0;
  double sigma_deg = 0.0;
  double turn_period_s = 0.0;
  double descent_rate_m_s = 0.0;
  double height_loss_per_turn_m = 0.0;
  std::vector<BracketPoint> bracket;  // the tested points the mode lies between
};

// The curves behind the paper's figures, per direction.
struct SpinCurves {
  struct Fig2 {  // Cm aerodynamic and inertial vs Ω̄ at the β nearest 0, one per α
    double alpha_deg = 0.0;
    double beta_deg = 0.0;
    std::vector<double> omega_b_2v, cm_aero, cm_inertial;
  };
  struct Fig3 {  // Ω̄ of pitch equilibrium vs α, one per β
    double beta_deg = 0.0;
    std::vector<double> alpha_deg, omega_b_2v;
  };
  struct Fig4 {  // Cl aerodynamic and inertial vs β at pitch equilibrium, one per α
    double alpha_deg = 0.0;
    std::vector<double> beta_deg, cl_aero, cl_inertial;
  };
  struct Equilibrium {  // Figs. 5, 6 and 7: along α at pitch and roll equilibrium
    double alpha_deg = 0.0;
    double beta_deg = 0.0;
    double omega_b_2v = 0.0;
    double cn_aero = 0.0;
    double cn_inertial = 0.0;
  };
  std::vector<Fig2> fig2;
  std::vector<Fig3> fig3;
  std::vector<Fig4> fig4;
  std::vector<Equilibrium> equilibria;
};

struct SpinPrediction {
  std::vector<SpinMode> modes;  // right then left, by α
  SpinCurves right;
  SpinCurves left;
  std::size_t points_used = 0;  // distinct (α, β, Ω̄) after repeats are combined
  double density_kg_m3 = 0.0;
  std::vector<std::string> notes;  // e.g. several roll roots at one α, which was kept
};

SpinPrediction predict_spins(const SpinPredictionInputs& in);

}  // namespace rotary::analysis

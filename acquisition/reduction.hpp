#pragma once
// Data reduction of one test point: whole revolutions from the encoder, wind-off
// zeros, calibration, the matching wind-off rotating tare, transfer to the MRC,
// coefficients with their uncertainty from the scatter between revolutions, flags.
// Each step is a pure function of explicit inputs (no I/O), so that a stored point
// can be reduced again from its raw blocks with a new calibration or tare.
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "acquisition/balance.hpp"
#include "acquisition/protocol.hpp"
#include "analysis/aircraft/aircraft.hpp"

namespace rotary::acquisition {

enum PointFlag : std::uint32_t {
  flag_too_few_revolutions = 1u << 0,
  flag_scatter_over_limit = 1u << 1,
  flag_saturated = 1u << 2,
  flag_no_tare = 1u << 3,      // wind-on point stored without tare subtraction
  flag_tare_fitted = 1u << 4,  // tare interpolated in Ω² (not measured at this Ω)
  flag_no_zero = 1u << 5,      // the run's zero point is missing
  // Reduced against the opening zero alone: the run has no closing zero (yet, while
  // it runs; or never, aborted or interrupted), or the rig gave no times.
  flag_no_closing_zero = 1u << 6,
};
// "too_few_revolutions,no_tare" etc.
std::string flag_names(std::uint32_t flags);

// A stretch of a point over which the bridges are averaged: one whole revolution of
// a rotating point, one tenth of the window of a static one.
struct Slice {
  Vector6 mean_bridges = Vector6::Zero();
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  std::size_t samples = 0;
  double q_pa = 0.0;  // mean of the tunnel records within the slice
};

struct AccumulatedPoint {
  std::vector<Slice> slices;
  std::size_t samples = 0;
  std::size_t saturated_samples = 0;
  double q_pa = 0.0;
  double velocity_m_s = 0.0;
  double density_kg_m3 = 0.0;
  double temperature_k = 0.0;
};

// Takes a point's blocks in order (the ingest guarantees it) and its tunnel records.
class PointAccumulator {
 public:
  PointAccumulator(const PointBegin& begin, double saturation_mv_v);
  void add(const SampleBlock& block);
  void add(const Tunnel& record);
  [[nodiscard]] AccumulatedPoint finish() const;
  [[nodiscard]] const PointBegin& begin() const { return begin_; }

 private:
  struct Bin {
    Vector6 sum = Vector6::Zero();
    std::size_t samples = 0;
    double t_begin_s = 0.0;
    double t_end_s = 0.0;
  };
  PointBegin begin_;
  bool rotating_;
  double saturation_;
  bool have_angle_ = false;
  double last_angle_ = 0.0;
  double travelled_ = 0.0;  // unwrapped angle since the first sample
  std::vector<Bin> bins_;   // revolutions, or fine time bins of a static point
  std::size_t samples_ = 0;
  std::size_t saturated_ = 0;
  std::vector<Tunnel> tunnel_;
};

struct TareRecord {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_rad_s = 0.0;
  Vector6 loads = Vector6::Zero();  // at the balance centre, after zero and calibration
  Vector6 uncertainty = Vector6::Zero();
};

struct TareMatch {
  Vector6 loads = Vector6::Zero();
  Vector6 uncertainty = Vector6::Zero();
  bool fitted = false;
};

// The tare for a wind-on point: a tare at the same α, β and Ω, else the fit
// loads = a + b Ω² through the tares at the same α, β (weight is constant in the
// turning frame, centrifugal and gyroscopic loads grow with Ω²), else none.
std::optional<TareMatch> match_tare(std::span<const TareRecord> tares, double alpha_deg, double beta_deg,
                                    double omega_rad_s);

struct ReductionLimits {
  std::size_t min_revolutions = 3;
  double max_force_uncertainty = 0.02;   // CX CY CZ
  double max_moment_uncertainty = 0.01;  // Cl Cm Cn
};

// A zero point's readings, and when: the middle of its window, seconds since the
// run started on the rig's clock (NaN when the rig does not say).
struct ZeroReading {
  Vector6 bridges = Vector6::Zero();
  double t_run_s = std::numeric_limits<double>::quiet_NaN();
};

// The run's zeros: each bridge's zero drifts slowly (temperature, creep), so a
// sample at time t is measured against the zero interpolated linearly in time
// between the opening and the closing zero point; the opening one alone when there
// is no closing one or no times (`interpolated` false).
struct RunZeros {
  std::optional<ZeroReading> opening;
  std::optional<ZeroReading> closing;
  [[nodiscard]] bool interpolates() const;
  [[nodiscard]] Vector6 at(double t_run_s) const;  // zero when there is no opening zero
};

struct ReductionInputs {
  PointBegin begin;  // its window_t_run_s places the samples on the run's clock
  AccumulatedPoint data;
  RunZeros zeros;
  BalanceCalibration calibration;
  ModelGeometry model;
  std::optional<TareMatch> tare;  // wind-on points
  ReductionLimits limits;
};

struct ReducedPoint {
  std::uint32_t flags = 0;
  Vector6 loads = Vector6::Zero();  // at the balance centre, zero and calibration applied, before tare
  Vector6 load_uncertainty = Vector6::Zero();
  std::optional<analysis::TestPoint> point;  // wind-on points: coefficients about the MRC
  std::size_t slices = 0;
  std::size_t samples = 0;
  double q_pa = 0.0;
  double velocity_m_s = 0.0;
};

ReducedPoint reduce_point(const ReductionInputs& in);

// The zero readings of a run: the mean bridges of its zero point.
Vector6 zero_bridges(const AccumulatedPoint& zero_point);
// The middle of a point's window, seconds after it opened (0 with no slices).
double window_middle_s(const AccumulatedPoint& p);
// … with their time: the window's start the point begin gave plus the middle of the window.
ZeroReading zero_reading(const PointBegin& begin, const AccumulatedPoint& zero_point);

}  // namespace rotary::acquisition

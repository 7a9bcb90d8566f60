#include "acquisition/reduction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analysis/aircraft/coefficients.hpp"
#include "analysis/aircraft/units.hpp"

namespace rotary::acquisition {
namespace {

using analysis::two_pi;
constexpr double static_bin_s = 0.01;  // a static point is kept in 10 ms bins, then sliced in ten
constexpr std::size_t static_slices = 10;

struct MeanAndError {
  Vector6 mean = Vector6::Zero();
  Vector6 standard_error = Vector6::Zero();
};

MeanAndError mean_and_error(const std::vector<Vector6>& values) {
  MeanAndError r;
  const auto n = static_cast<double>(values.size());
  if (values.empty()) return r;
  for (const auto& v : values) r.mean += v;
  r.mean /= n;
  if (values.size() < 2) return r;
  Vector6 ss = Vector6::Zero();
  for (const auto& v : values) ss += (v - r.mean).cwiseAbs2();
  r.standard_error = (ss / (n - 1.0) / n).cwiseSqrt();
  return r;
}

// Coefficients are linear in the loads: this is the matrix, for propagating errors.
Matrix6 coefficient_map(const ModelGeometry& g, double q_pa) {
  Matrix6 m;
  for (int k = 0; k < 6; ++k) {
    Vector6 unit = Vector6::Zero();
    unit[k] = 1.0;
    const auto c = coefficients_from_loads(g, unit, q_pa).as_array();
    for (int j = 0; j < 6; ++j) m(j, k) = c[static_cast<std::size_t>(j)];
  }
  return m;
}

Vector6 to_vector(const analysis::BodyCoefficients& c) {
  Vector6 v;
  v << c.cx, c.cy, c.cz, c.cl, c.cm, c.cn;
  return v;
}

}  // namespace

std::string flag_names(std::uint32_t flags) {
  static const std::pair<std::uint32_t, const char*> names[] = {{flag_too_few_revolutions, "too_few_revolutions"},
                                                                {flag_scatter_over_limit, "scatter_over_limit"},
                                                                {flag_saturated, "saturated"},
                                                                {flag_no_tare, "no_tare"},
                                                                {flag_tare_fitted, "tare_fitted"},
                                                                {flag_no_zero, "no_zero"},
                                                                {flag_no_closing_zero, "no_closing_zero"}};
  std::string out;
  for (const auto& [bit, name] : names) {
    if ((flags & bit) == 0) continue;
    if (!out.empty()) out += ',';
    out += name;
  }
  return out;
}

PointAccumulator::PointAccumulator(const PointBegin& begin, double saturation_mv_v)
    : begin_(begin), rotating_(begin.omega_rad_s != 0.0), saturation_(saturation_mv_v) {}

void PointAccumulator::add(const SampleBlock& block) {
  const float* s = block.samples.data();
  for (std::size_t i = 0; i < block.count(); ++i, s += sample_floats) {
    const double t = block.t0_s + static_cast<double>(s[0]);
    std::size_t bin = 0;
    if (rotating_) {
      const double angle = s[1];
      if (have_angle_) {
        double step = angle - last_angle_;
        if (step > std::numbers::pi) step -= two_pi;
        if (step < -std::numbers::pi) step += two_pi;
        travelled_ += step;
      }
      have_angle_ = true;
      last_angle_ = angle;
      bin = static_cast<std::size_t>(std::floor(std::abs(travelled_) / two_pi));
    } else {
      bin = static_cast<std::size_t>(std::max(0.0, std::floor(t / static_bin_s)));
    }
    if (bin >= bins_.size()) {
      bins_.resize(bin + 1);
      bins_[bin].t_begin_s = t;
    }
    Bin& b = bins_[bin];
    if (b.samples == 0) b.t_begin_s = t;
    b.t_end_s = t;
    for (int j = 0; j < 6; ++j) {
      const float v = s[2 + j];
      b.sum[j] += v;
      if (std::abs(v) >= saturation_) ++saturated_;
    }
    ++b.samples;
    ++samples_;
  }
}

void PointAccumulator::add(const Tunnel& record) { tunnel_.push_back(record); }

AccumulatedPoint PointAccumulator::finish() const {
  AccumulatedPoint out;
  out.samples = samples_;
  out.saturated_samples = saturated_;
  if (!tunnel_.empty()) {
    for (const auto& r : tunnel_) {
      out.q_pa += r.q_pa;
      out.velocity_m_s += r.velocity_m_s;
      out.density_kg_m3 += r.density_kg_m3;
      out.temperature_k += r.temperature_k;
    }
    const auto n = static_cast<double>(tunnel_.size());
    out.q_pa /= n;
    out.velocity_m_s /= n;
    out.density_kg_m3 /= n;
    out.temperature_k /= n;
  }
  const auto make_slice = [&](const Vector6& sum, std::size_t samples, double t0, double t1) {
    Slice sl;
    sl.mean_bridges = sum / static_cast<double>(samples);
    sl.samples = samples;
    sl.t_begin_s = t0;
    sl.t_end_s = t1;
    double q = 0.0;
    std::size_t n = 0;
    for (const auto& r : tunnel_) {
      if (r.t_s >= t0 && r.t_s <= t1) {
        q += r.q_pa;
        ++n;
      }
    }
    sl.q_pa = n > 0 ? q / static_cast<double>(n) : out.q_pa;
    out.slices.push_back(sl);
  };
  if (rotating_) {
    // The revolution the last sample fell in is unfinished: only those before it count.
    for (std::size_t k = 0; k + 1 < bins_.size(); ++k) {
      if (bins_[k].samples > 0) make_slice(bins_[k].sum, bins_[k].samples, bins_[k].t_begin_s, bins_[k].t_end_s);
    }
    return out;
  }
  const std::size_t per_slice = std::max<std::size_t>(1, bins_.size() / static_slices);
  for (std::size_t first = 0; first + per_slice <= bins_.size(); first += per_slice) {
    Vector6 sum = Vector6::Zero();
    std::size_t samples = 0;
    for (std::size_t k = first; k < first + per_slice; ++k) {
      sum += bins_[k].sum;
      samples += bins_[k].samples;
    }
    if (samples > 0) make_slice(sum, samples, bins_[first].t_begin_s, bins_[first + per_slice - 1].t_end_s);
  }
  return out;
}

std::optional<TareMatch> match_tare(std::span<const TareRecord> tares, double alpha_deg, double beta_deg,
                                    double omega_rad_s) {
  constexpr double angle_tolerance_deg = 1e-6;
  std::vector<const TareRecord*> same_attitude;
  for (const auto& t : tares) {
    if (std::abs(t.alpha_deg - alpha_deg) <= angle_tolerance_deg &&
        std::abs(t.beta_deg - beta_deg) <= angle_tolerance_deg) {
      same_attitude.push_back(&t);
    }
  }
  if (same_attitude.empty()) return std::nullopt;
  // The same physical rate: tare runs are made for the wind-on velocity, so the
  // arithmetic that gives Ω is the same and the values agree to rounding.
  const double rate_tolerance = 1e-9 * std::max(1.0, std::abs(omega_rad_s));
  std::vector<const TareRecord*> exact;
  for (const auto* t : same_attitude) {
    if (std::abs(std::abs(t->omega_rad_s) - std::abs(omega_rad_s)) <= rate_tolerance) exact.push_back(t);
  }
  if (!exact.empty()) {
    TareMatch m;
    Vector6 var = Vector6::Zero();
    for (const auto* t : exact) {
      m.loads += t->loads;
      var += t->uncertainty.cwiseAbs2();
    }
    const auto n = static_cast<double>(exact.size());
    m.loads /= n;
    m.uncertainty = var.cwiseSqrt() / n;
    return m;
  }
  // Least squares of loads = a + b·Ω² over the tares at this attitude, each weighted
  // by its uncertainty; the prediction's variance follows from the normal equations.
  std::vector<double> w2;
  for (const auto* t : same_attitude) w2.push_back(t->omega_rad_s * t->omega_rad_s);
  const auto [lo, hi] = std::minmax_element(w2.begin(), w2.end());
  if (*hi - *lo <= 1e-12) return std::nullopt;
  TareMatch m;
  m.fitted = true;
  const double x = omega_rad_s * omega_rad_s;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < same_attitude.size(); ++i) {
      const double u = same_attitude[i]->uncertainty[k];
      const double weight = 1.0 / std::max(u * u, 1e-24);
      const Eigen::Vector2d row(1.0, w2[i]);
      normal += weight * row * row.transpose();
      rhs += weight * row * same_attitude[i]->loads[k];
    }
    const Eigen::Matrix2d cov = normal.inverse();
    const Eigen::Vector2d ab = cov * rhs;
    const Eigen::Vector2d at(1.0, x);
    m.loads[k] = at.dot(ab);
    m.uncertainty[k] = std::sqrt(std::max(0.0, at.dot(cov * at)));
  }
  return m;
}

Vector6 zero_bridges(const AccumulatedPoint& zero_point) {
  Vector6 sum = Vector6::Zero();
  std::size_t n = 0;
  for (const auto& s : zero_point.slices) {
    sum += s.mean_bridges * static_cast<double>(s.samples);
    n += s.samples;
  }
  return n > 0 ? Vector6(sum / static_cast<double>(n)) : Vector6(Vector6::Zero());
}

double window_middle_s(const AccumulatedPoint& p) {
  if (p.slices.empty()) return 0.0;
  return 0.5 * (p.slices.front().t_begin_s + p.slices.back().t_end_s);
}

ZeroReading zero_reading(const PointBegin& begin, const AccumulatedPoint& zero_point) {
  return {zero_bridges(zero_point), begin.window_t_run_s + window_middle_s(zero_point)};
}

bool RunZeros::interpolates() const {
  return opening && closing && std::isfinite(opening->t_run_s) && std::isfinite(closing->t_run_s) &&
         closing->t_run_s > opening->t_run_s;
}

Vector6 RunZeros::at(double t_run_s) const {
  if (!opening) return Vector6::Zero();
  if (!interpolates() || !std::isfinite(t_run_s)) return opening->bridges;
  const double f = (t_run_s - opening->t_run_s) / (closing->t_run_s - opening->t_run_s);
  return opening->bridges + std::clamp(f, 0.0, 1.0) * (closing->bridges - opening->bridges);
}

ReducedPoint reduce_point(const ReductionInputs& in) {
  ReducedPoint out;
  const auto& data = in.data;
  out.slices = data.slices.size();
  out.samples = data.samples;
  out.q_pa = data.q_pa;
  out.velocity_m_s = data.velocity_m_s;
  if (data.saturated_samples > 0) out.flags |= flag_saturated;
  const bool rotating = in.begin.omega_rad_s != 0.0;
  if ((rotating && data.slices.size() < in.limits.min_revolutions) || data.slices.size() < 2) {
    out.flags |= flag_too_few_revolutions;
  }
  if (!in.zeros.opening) out.flags |= flag_no_zero;
  const bool timed = in.zeros.interpolates() && std::isfinite(in.begin.window_t_run_s);
  if (in.zeros.opening && !timed) out.flags |= flag_no_closing_zero;

  // Loads per slice, each against the zero at its own time, then their mean and
  // its standard error.
  std::vector<Vector6> slice_loads;
  slice_loads.reserve(data.slices.size());
  for (const auto& s : data.slices) {
    const Vector6 zero = in.zeros.at(in.begin.window_t_run_s + 0.5 * (s.t_begin_s + s.t_end_s));
    slice_loads.push_back(in.calibration.loads(s.mean_bridges - zero));
  }
  const MeanAndError loads = mean_and_error(slice_loads);
  out.loads = loads.mean;
  out.load_uncertainty = loads.standard_error;
  if (in.begin.kind != PointKind::wind_on || data.slices.empty()) return out;

  // Coefficients per slice (each with its own dynamic pressure), so that the scatter
  // includes the tunnel's fluctuations as well as the balance's.
  Vector6 tare = Vector6::Zero();
  if (in.tare) {
    tare = in.tare->loads;
    if (in.tare->fitted) out.flags |= flag_tare_fitted;
  } else {
    out.flags |= flag_no_tare;  // stored as measured, flagged: never a guessed correction
  }
  std::vector<Vector6> slice_coefficients;
  for (std::size_t i = 0; i < data.slices.size(); ++i) {
    const double q = data.slices[i].q_pa > 0.0 ? data.slices[i].q_pa : data.q_pa;
    slice_coefficients.push_back(to_vector(coefficients_from_loads(in.model, slice_loads[i] - tare, q)));
  }
  const MeanAndError c = mean_and_error(slice_coefficients);
  Vector6 u2 = c.standard_error.cwiseAbs2();
  if (in.tare) u2 += (coefficient_map(in.model, data.q_pa) * in.tare->uncertainty.asDiagonal()).rowwise().squaredNorm();
  const Vector6 u = u2.cwiseSqrt();
  if (u.head<3>().maxCoeff() > in.limits.max_force_uncertainty ||
      u.tail<3>().maxCoeff() > in.limits.max_moment_uncertainty) {
    out.flags |= flag_scatter_over_limit;
  }

  analysis::TestPoint p;
  p.alpha_deg = in.begin.alpha_deg;
  p.beta_deg = in.begin.beta_deg;
  p.omega_b_2v = in.begin.omega_b_2v;
  p.controls = {in.begin.de_deg, in.begin.da_deg, in.begin.dr_deg};
  p.coefficients = {c.mean[0], c.mean[1], c.mean[2], c.mean[3], c.mean[4], c.mean[5]};
  constexpr double deg = std::numbers::pi / 180.0;
  p.lift_drag = analysis::lift_drag_from_body(p.alpha_deg * deg, p.beta_deg * deg, c.mean[0], c.mean[1], c.mean[2]);
  if (data.slices.size() >= 2) p.uncertainty = std::array<double, 6>{u[0], u[1], u[2], u[3], u[4], u[5]};
  out.point = p;
  return out;
}

}  // namespace rotary::acquisition

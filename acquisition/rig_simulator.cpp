#include "acquisition/rig_simulator.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analysis/aircraft/units.hpp"

namespace rotary::acquisition {
namespace {

using analysis::two_pi;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

double smoothstep(double x, double from, double to) {
  const double t = std::clamp((x - from) / (to - from), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// A first-order Gauss–Markov process of unit variance, stepped every `dt`.
struct GaussMarkov {
  double value = 0.0;
  double keep = 0.0;
  double fresh = 1.0;
  GaussMarkov(double dt, double tau) : keep(std::exp(-dt / tau)), fresh(std::sqrt(1.0 - keep * keep)) {}
  template <class Rng>
  void step(Rng& rng, boost::random::normal_distribution<double>& normal) {
    value = keep * value + fresh * normal(rng);
  }
};

}  // namespace

double arm_rate_rad_s(const RunPlan& plan, const SetPoint& p) {
  return 2.0 * plan.velocity_m_s * p.omega_b_2v / plan.model.span_m;
}

RigSimulator::RigSimulator(RigCharacteristics rig, RunPlan plan) : rig_(std::move(rig)), plan_(std::move(plan)) {
  if (plan_.kind == PointKind::zero) throw std::invalid_argument("a run plan is wind-on or tare");
  if (plan_.kind == PointKind::wind_on && !plan_.truth)
    throw std::invalid_argument("a wind-on run needs a truth model");
  if (plan_.sample_rate_hz <= 0.0 || plan_.velocity_m_s <= 0.0)
    throw std::invalid_argument("bad sample rate or velocity");
  boost::random::mt19937_64 rng(splitmix64(rig_.seed));
  boost::random::normal_distribution<double> normal;
  boost::random::uniform_real_distribution<double> phase(0.0, two_pi);
  for (int k = 0; k < 6; ++k) {
    zero_offsets_[k] = rig_.zero_offset_mv_v * normal(rng);
    drift_rates_[k] = rig_.drift_mv_v_per_s * (normal(rng) >= 0.0 ? 1.0 : -1.0);
    vibration_phases_[k] = phase(rng);
  }
  double t = 0.0;
  for (std::size_t i = 0; i < point_count(); ++i) {
    point_start_s_.push_back(t);
    t += point_duration_s(i);
  }
}

PointBegin RigSimulator::point_begin(std::size_t index) const {
  PointBegin b;
  b.run_id = plan_.run_id;
  b.point = static_cast<std::uint32_t>(index);
  b.sample_rate_hz = plan_.sample_rate_hz;
  b.de_deg = plan_.controls.de_deg;
  b.da_deg = plan_.controls.da_deg;
  b.dr_deg = plan_.controls.dr_deg;
  b.window_t_run_s = point_start_s_.at(index) + point_duration_s(index) - window_s(index);
  if (is_zero(index)) {
    b.kind = PointKind::zero;
    return b;
  }
  const SetPoint& p = plan_.points.at(index - 1);
  b.kind = plan_.kind;
  b.alpha_deg = p.alpha_deg;
  b.beta_deg = p.beta_deg;
  b.omega_b_2v = p.omega_b_2v;
  b.omega_rad_s = arm_rate_rad_s(plan_, p);
  b.revolutions = b.omega_rad_s == 0.0 ? 0 : plan_.revolutions;
  return b;
}

double window_s(const RunPlan& plan, std::size_t index) {
  if (index == 0 || index > plan.points.size()) return 1.0;  // a zero point
  const double omega = std::abs(arm_rate_rad_s(plan, plan.points.at(index - 1)));
  if (omega == 0.0) return plan.static_window_s;
  // A little more than the revolutions asked for: the window never starts or ends
  // on a revolution boundary, and the reduction must find the whole ones.
  return (plan.revolutions + 0.3) * two_pi / omega;
}

std::uint64_t raw_bytes_estimate(const RunPlan& plan) {
  const std::size_t points = plan.points.size() + (plan.closing_zero ? 2 : 1);
  double bytes = 0.0;
  for (std::size_t i = 0; i < points; ++i) {
    const double samples = std::ceil(window_s(plan, i) * plan.sample_rate_hz);
    bytes += samples * sample_floats * sizeof(float) * 1.01 + 4096.0;  // blocks' headers, the point's rows
  }
  return static_cast<std::uint64_t>(bytes);
}

double RigSimulator::window_s(std::size_t index) const { return acquisition::window_s(plan_, index); }

double RigSimulator::point_duration_s(std::size_t index) const {
  return (is_zero(index) ? 0.0 : plan_.spin_up_s + plan_.settle_s) + window_s(index);
}

namespace {

// The loads of one point that stay from sample to sample: the part that does not
// depend on the air, what each coefficient adds per pascal of dynamic pressure, the
// truth's coefficients, and how rough the flow is (rms of the coefficients).
struct PointLoads {
  double q0_pa = 0.0;
  Vector6 fixed = Vector6::Zero();
  Matrix6 per_q = Matrix6::Zero();
  Vector6 coefficients = Vector6::Zero();
  Vector6 unsteady_rms = Vector6::Zero();
};

PointLoads point_loads(const RunPlan& plan, const RigCharacteristics& rig, const PointBegin& begin) {
  PointLoads out;
  const bool wind_on = begin.kind == PointKind::wind_on;
  if (wind_on) out.q0_pa = 0.5 * plan.density_kg_m3 * plan.velocity_m_s * plan.velocity_m_s;
  const double omega = begin.omega_rad_s;
  if (begin.kind != PointKind::zero) {
    LoadInputs in{begin.alpha_deg, begin.beta_deg, omega, 0.0, {}};
    out.fixed = balance_loads(plan.model, in);
  }
  if (wind_on) {
    const analysis::FlowState flow{begin.alpha_deg, begin.beta_deg, begin.omega_b_2v, plan.controls};
    const auto c = plan.truth->coefficients(flow).as_array();
    for (int k = 0; k < 6; ++k) {
      out.coefficients[k] = c[static_cast<std::size_t>(k)];
      std::array<double, 6> unit{};
      unit[static_cast<std::size_t>(k)] = 1.0;
      LoadInputs in{begin.alpha_deg, begin.beta_deg, omega, 1.0, analysis::BodyCoefficients::from_array(unit)};
      out.per_q.col(k) = balance_loads(plan.model, in) - out.fixed;
    }
  }
  const double separated = smoothstep(std::abs(begin.alpha_deg), 10.0, 30.0);
  const double roughness = 1.0 + (rig.unsteady_separated_factor - 1.0) * separated;
  out.unsteady_rms << Eigen::Vector3d::Constant(rig.unsteady_force * roughness),
      Eigen::Vector3d::Constant(rig.unsteady_moment * roughness);
  return out;
}

// The bridges' part of a rig that is fixed for the run.
struct BridgeErrors {
  const Vector6& zero_offsets;
  const Vector6& drift_rates;
  const Vector6& vibration_phases;
};

// The samples of one point's window, a block at a time. The random processes are
// seeded by the point's index, so point i is the same whichever point a run starts
// at (resume), and they are drawn in one fixed order: the same seeds, the same bytes.
class WindowSamples {
 public:
  WindowSamples(const RunPlan& plan, const RigCharacteristics& rig, const PointBegin& begin, std::size_t index,
                double window_start_s, BridgeErrors errors)
      : plan_(plan),
        rig_(rig),
        begin_(begin),
        loads_(point_loads(plan, rig, begin)),
        errors_(errors),
        window_start_s_(window_start_s),
        dt_(1.0 / plan.sample_rate_hz),
        // Flow and tunnel fluctuations change slowly: step them at 500 Hz, hold between.
        step_every_(static_cast<std::uint64_t>(std::max(1.0, std::round(plan.sample_rate_hz / 500.0)))),
        rng_(splitmix64(plan.seed ^ splitmix64(index + 1))),
        q_noise_(dt_ * static_cast<double>(step_every_), rig.q_correlation_s),
        flow_noise_(make_flow_noise(dt_ * static_cast<double>(step_every_), rig.unsteady_correlation_s)),
        vibration_mv_v_(begin.omega_rad_s == 0.0
                            ? 0.0
                            : rig.vibration_mv_v *
                                  std::min(5.0, std::pow(begin.omega_rad_s / rig.vibration_reference_rad_s, 2.0))) {
    boost::random::uniform_real_distribution<double> uniform(0.0, two_pi);
    psi0_ = uniform(rng_);
  }

  // Samples first … first + n − 1 into `out` (8 floats each), and the tunnel's own
  // records (50 a second) that fall among them.
  void fill(std::uint64_t first, std::uint64_t n, float* out, std::vector<Tunnel>& records) {
    const bool wind_on = begin_.kind == PointKind::wind_on;
    const double omega = begin_.omega_rad_s;
    const double t0 = static_cast<double>(first) * dt_;
    const auto& cal = rig_.balance;
    for (std::uint64_t s = 0; s < n; ++s) {
      const std::uint64_t k = first + s;
      if (k % step_every_ == 0) {
        q_noise_.step(rng_, normal_);
        for (auto& g : flow_noise_) g.step(rng_, normal_);
      }
      const double t = static_cast<double>(k) * dt_;
      const double q = loads_.q0_pa * (1.0 + rig_.q_fluctuation * q_noise_.value);
      if (t >= next_tunnel_s_) {
        records.push_back(Tunnel{plan_.run_id, begin_.point, t, q, std::sqrt(2.0 * q / plan_.density_kg_m3),
                                 plan_.density_kg_m3, plan_.temperature_k});
        next_tunnel_s_ += tunnel_period_s;
      }
      const double psi = psi0_ + omega * t;
      loads_now_ = loads_.fixed;
      if (wind_on) {
        Vector6 c = loads_.coefficients;
        for (int j = 0; j < 6; ++j) c[j] += loads_.unsteady_rms[j] * flow_noise_[static_cast<std::size_t>(j)].value;
        loads_now_ += q * (loads_.per_q * c);
      }
      bridges_ = cal.bridges(loads_now_) + errors_.zero_offsets + errors_.drift_rates * (window_start_s_ + t);
      out[0] = static_cast<float>(t - t0);
      out[1] = static_cast<float>(std::fmod(std::fmod(psi, two_pi) + two_pi, two_pi));
      for (int j = 0; j < 6; ++j) {
        double b = bridges_[j] + rig_.white_noise_mv_v * normal_(rng_);
        if (vibration_mv_v_ != 0.0) b += vibration_mv_v_ * std::sin(psi + errors_.vibration_phases[j]);
        out[2 + j] = static_cast<float>(std::clamp(b, -rig_.saturation_mv_v, rig_.saturation_mv_v));
      }
      out += sample_floats;
    }
  }

 private:
  static constexpr double tunnel_period_s = 0.02;

  static std::array<GaussMarkov, 6> make_flow_noise(double dt, double tau) {
    return {GaussMarkov(dt, tau), GaussMarkov(dt, tau), GaussMarkov(dt, tau),
            GaussMarkov(dt, tau), GaussMarkov(dt, tau), GaussMarkov(dt, tau)};
  }

  const RunPlan& plan_;
  const RigCharacteristics& rig_;
  const PointBegin& begin_;
  PointLoads loads_;
  BridgeErrors errors_;
  double window_start_s_;
  double dt_;
  std::uint64_t step_every_;
  boost::random::mt19937_64 rng_;
  boost::random::normal_distribution<double> normal_;
  GaussMarkov q_noise_;
  std::array<GaussMarkov, 6> flow_noise_;
  double vibration_mv_v_;
  double psi0_ = 0.0;
  double next_tunnel_s_ = 0.0;
  Vector6 loads_now_;
  Vector6 bridges_;
};

}  // namespace

bool RigSimulator::stream_point(std::size_t index, const Emit& emit, const Wait& wait) const {
  const PointBegin begin = point_begin(index);
  if (!wait(0.0)) return false;
  emit(begin);
  // The arm spins up and settles before the window opens; pacing counts that time too.
  const double before_window_s = point_duration_s(index) - window_s(index);
  WindowSamples samples(plan_, rig_, begin, index, point_start_s_[index] + before_window_s,
                        {zero_offsets_, drift_rates_, vibration_phases_});
  const double fs = plan_.sample_rate_hz;
  const double dt = 1.0 / fs;
  const auto total = static_cast<std::uint64_t>(std::floor(window_s(index) * fs));
  const auto block_size = static_cast<std::uint64_t>(std::clamp(std::round(fs / 10.0), 64.0, 4096.0));
  std::uint32_t tunnel_records = 0;
  std::uint32_t blocks = 0;
  std::vector<Tunnel> records;
  for (std::uint64_t first = 0; first < total; first += block_size) {
    const std::uint64_t n = std::min(block_size, total - first);
    if (!wait(before_window_s + static_cast<double>(first + n) * dt)) return false;
    SampleBlock block;
    block.run_id = plan_.run_id;
    block.point = begin.point;
    block.block = blocks++;
    block.t0_s = static_cast<double>(first) * dt;
    block.samples.resize(n * sample_floats);
    records.clear();
    samples.fill(first, n, block.samples.data(), records);
    for (const auto& r : records) emit(r);
    tunnel_records += static_cast<std::uint32_t>(records.size());
    emit(block);
  }
  emit(PointEnd{plan_.run_id, begin.point, blocks, total, tunnel_records});
  return true;
}

}  // namespace rotary::acquisition

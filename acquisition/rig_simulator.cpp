#include "acquisition/rig_simulator.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rotary::acquisition {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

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
  if (index == 0) {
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

double RigSimulator::window_s(std::size_t index) const {
  if (index == 0) return 1.0;
  const double omega = std::abs(arm_rate_rad_s(plan_, plan_.points.at(index - 1)));
  if (omega == 0.0) return plan_.static_window_s;
  // A little more than the revolutions asked for: the window never starts or ends
  // on a revolution boundary, and the reduction must find the whole ones.
  return (plan_.revolutions + 0.3) * two_pi / omega;
}

double RigSimulator::point_duration_s(std::size_t index) const {
  return (index == 0 ? 0.0 : plan_.spin_up_s + plan_.settle_s) + window_s(index);
}

bool RigSimulator::stream_point(std::size_t index, const Emit& emit, const Wait& wait) const {
  const PointBegin begin = point_begin(index);
  if (!wait(0.0)) return false;
  emit(begin);

  boost::random::mt19937_64 rng(splitmix64(plan_.seed ^ splitmix64(index + 1)));
  boost::random::normal_distribution<double> normal;
  boost::random::uniform_real_distribution<double> uniform(0.0, two_pi);
  const bool wind_on = begin.kind == PointKind::wind_on;
  const double omega = begin.omega_rad_s;
  const double q0 = wind_on ? 0.5 * plan_.density_kg_m3 * plan_.velocity_m_s * plan_.velocity_m_s : 0.0;

  // Loads = the part that does not depend on the air + q · (A · coefficients).
  Vector6 fixed = Vector6::Zero();
  Matrix6 per_q = Matrix6::Zero();
  Vector6 coefficients = Vector6::Zero();
  if (begin.kind != PointKind::zero) {
    LoadInputs in{begin.alpha_deg, begin.beta_deg, omega, 0.0, {}};
    fixed = balance_loads(plan_.model, in);
  }
  if (wind_on) {
    const analysis::FlowState flow{begin.alpha_deg, begin.beta_deg, begin.omega_b_2v, plan_.controls};
    const auto c = plan_.truth->coefficients(flow).as_array();
    for (int k = 0; k < 6; ++k) {
      coefficients[k] = c[static_cast<std::size_t>(k)];
      std::array<double, 6> unit{};
      unit[static_cast<std::size_t>(k)] = 1.0;
      LoadInputs in{begin.alpha_deg, begin.beta_deg, omega, 1.0, analysis::BodyCoefficients::from_array(unit)};
      per_q.col(k) = balance_loads(plan_.model, in) - fixed;
    }
  }
  const double separated = smoothstep(std::abs(begin.alpha_deg), 10.0, 30.0);
  const double roughness = 1.0 + (rig_.unsteady_separated_factor - 1.0) * separated;
  Vector6 unsteady_rms;
  unsteady_rms << Eigen::Vector3d::Constant(rig_.unsteady_force * roughness),
      Eigen::Vector3d::Constant(rig_.unsteady_moment * roughness);

  const double fs = plan_.sample_rate_hz;
  const double dt = 1.0 / fs;
  const auto total = static_cast<std::uint64_t>(std::floor(window_s(index) * fs));
  const auto block_size = static_cast<std::uint64_t>(std::clamp(std::round(fs / 10.0), 64.0, 4096.0));
  // Flow and tunnel fluctuations change slowly: step them at 500 Hz, hold between.
  const auto step_every = static_cast<std::uint64_t>(std::max(1.0, std::round(fs / 500.0)));
  GaussMarkov q_noise(dt * static_cast<double>(step_every), rig_.q_correlation_s);
  std::array<GaussMarkov, 6> flow_noise{GaussMarkov(dt * static_cast<double>(step_every), rig_.unsteady_correlation_s),
                                        GaussMarkov(dt * static_cast<double>(step_every), rig_.unsteady_correlation_s),
                                        GaussMarkov(dt * static_cast<double>(step_every), rig_.unsteady_correlation_s),
                                        GaussMarkov(dt * static_cast<double>(step_every), rig_.unsteady_correlation_s),
                                        GaussMarkov(dt * static_cast<double>(step_every), rig_.unsteady_correlation_s),
                                        GaussMarkov(dt * static_cast<double>(step_every), rig_.unsteady_correlation_s)};
  const double psi0 = uniform(rng);
  const double vib =
      omega == 0.0 ? 0.0 : rig_.vibration_mv_v * std::min(5.0, std::pow(omega / rig_.vibration_reference_rad_s, 2.0));
  // The arm spins up and settles before the window opens; pacing counts that time too.
  const double before_window_s = point_duration_s(index) - window_s(index);
  const double window_start_s = point_start_s_[index] + before_window_s;
  const auto& cal = rig_.balance;

  std::uint32_t tunnel_records = 0;
  constexpr double tunnel_period_s = 0.02;
  double next_tunnel_s = 0.0;
  std::uint32_t blocks = 0;
  Vector6 loads;
  Vector6 bridges;
  for (std::uint64_t first = 0; first < total; first += block_size) {
    const std::uint64_t n = std::min(block_size, total - first);
    const double t0 = static_cast<double>(first) * dt;
    const double t_end = static_cast<double>(first + n) * dt;
    if (!wait(before_window_s + t_end)) return false;
    SampleBlock block;
    block.run_id = plan_.run_id;
    block.point = begin.point;
    block.block = blocks++;
    block.t0_s = t0;
    block.samples.resize(n * sample_floats);
    float* out = block.samples.data();
    std::vector<Tunnel> records;
    for (std::uint64_t s = 0; s < n; ++s) {
      const std::uint64_t k = first + s;
      if (k % step_every == 0) {
        q_noise.step(rng, normal);
        for (auto& g : flow_noise) g.step(rng, normal);
      }
      const double t = static_cast<double>(k) * dt;
      if (t >= next_tunnel_s) {
        // The tunnel's own instruments, 50 times a second.
        const double q = q0 * (1.0 + rig_.q_fluctuation * q_noise.value);
        records.push_back(Tunnel{plan_.run_id, begin.point, t, q, std::sqrt(2.0 * q / plan_.density_kg_m3),
                                 plan_.density_kg_m3, plan_.temperature_k});
        next_tunnel_s += tunnel_period_s;
      }
      const double psi = psi0 + omega * t;
      loads = fixed;
      if (wind_on) {
        Vector6 c = coefficients;
        for (int j = 0; j < 6; ++j) c[j] += unsteady_rms[j] * flow_noise[static_cast<std::size_t>(j)].value;
        loads += q0 * (1.0 + rig_.q_fluctuation * q_noise.value) * (per_q * c);
      }
      bridges = cal.bridges(loads) + zero_offsets_ + drift_rates_ * (window_start_s + t);
      out[0] = static_cast<float>(t - t0);
      out[1] = static_cast<float>(std::fmod(std::fmod(psi, two_pi) + two_pi, two_pi));
      for (int j = 0; j < 6; ++j) {
        double b = bridges[j] + rig_.white_noise_mv_v * normal(rng);
        if (vib != 0.0) b += vib * std::sin(psi + vibration_phases_[j]);
        out[2 + j] = static_cast<float>(std::clamp(b, -rig_.saturation_mv_v, rig_.saturation_mv_v));
      }
      out += sample_floats;
    }
    for (const auto& r : records) emit(r);
    tunnel_records += static_cast<std::uint32_t>(records.size());
    emit(block);
  }
  emit(PointEnd{plan_.run_id, begin.point, blocks, total, tunnel_records});
  return true;
}

}  // namespace rotary::acquisition

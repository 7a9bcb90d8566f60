#include "analysis/simulation/spin_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "analysis/aircraft/units.hpp"
#include "analysis/text/enum_names.hpp"

namespace rotary::analysis {
namespace {

void check(const SpinTrace& tr) {
  const std::size_t n = tr.t_s.size();
  for (const auto* c : {&tr.altitude_m, &tr.velocity_m_s, &tr.alpha_deg, &tr.beta_deg, &tr.phi_deg, &tr.theta_deg,
                        &tr.p_rad_s, &tr.q_rad_s, &tr.r_rad_s}) {
    if (c->size() != n) throw std::invalid_argument("spin_metrics: the trace's columns differ in length");
  }
  for (const auto* c : {&tr.aoa_units, &tr.ias_kt, &tr.turn_needle, &tr.load_factor}) {
    if (!c->empty() && c->size() != n)
      throw std::invalid_argument("spin_metrics: the trace's columns differ in length");
  }
  if (!tr.outside_data.empty() && tr.outside_data.size() != n) {
    throw std::invalid_argument("spin_metrics: the trace's columns differ in length");
  }
  if (n < 2) throw std::invalid_argument("spin_metrics: a trace needs at least two samples");
  for (std::size_t i = 1; i < n; ++i) {
    if (!(tr.t_s[i] > tr.t_s[i - 1])) {
      throw std::invalid_argument("spin_metrics: times must increase (sample " + std::to_string(i) + ")");
    }
  }
}

// Linear interpolation of a column at time t (clamped to the trace).
double at(const std::vector<double>& t, const std::vector<double>& v, double time) {
  if (time <= t.front()) return v.front();
  if (time >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  const auto i = static_cast<std::size_t>(it - t.begin());
  const double f = (time - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + f * (v[i] - v[i - 1]);
}

// The first time after `from` at which `v` reaches `level` going up (interpolated).
std::optional<double> first_reaching(const std::vector<double>& t, const std::vector<double>& v, double level,
                                     double from) {
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] < from) continue;
    if (v[i - 1] < level && v[i] >= level) return t[i - 1] + (level - v[i - 1]) / (v[i] - v[i - 1]) * (t[i] - t[i - 1]);
  }
  return std::nullopt;
}

Oscillation oscillation(const std::vector<double>& t, const std::vector<double>& v, std::size_t i0, std::size_t i1) {
  Oscillation o;
  const auto first = v.begin() + static_cast<std::ptrdiff_t>(i0);
  const auto last = v.begin() + static_cast<std::ptrdiff_t>(i1) + 1;
  const auto [mn, mx] = std::minmax_element(first, last);
  o.min = *mn;
  o.max = *mx;
  o.amplitude = 0.5 * (o.max - o.min);
  // Time-weighted mean, so that a non-uniform output rate does not bias it.
  double area = 0.0;
  for (std::size_t i = i0 + 1; i <= i1; ++i) area += 0.5 * (v[i] + v[i - 1]) * (t[i] - t[i - 1]);
  o.mean = i1 > i0 ? area / (t[i1] - t[i0]) : v[i0];
  std::vector<double> ups;
  for (std::size_t i = i0 + 1; i <= i1; ++i) {
    if (v[i - 1] < o.mean && v[i] >= o.mean) {
      ups.push_back(t[i - 1] + (o.mean - v[i - 1]) / (v[i] - v[i - 1]) * (t[i] - t[i - 1]));
    }
  }
  if (ups.size() >= 2) o.period_s = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
  return o;
}

struct Turning {
  std::vector<double> rate_rad_s;  // about the vertical
  std::vector<double> turns;       // accumulated, signed
};

Turning turning(const SpinTrace& tr) {
  Turning out;
  const std::size_t n = tr.t_s.size();
  out.rate_rad_s.resize(n);
  out.turns.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.rate_rad_s[i] = vertical_turn_rate_rad_s(tr.phi_deg[i] * rad_per_deg, tr.theta_deg[i] * rad_per_deg,
                                                 tr.p_rad_s[i], tr.q_rad_s[i], tr.r_rad_s[i]);
  }
  for (std::size_t i = 1; i < n; ++i) {
    const double d_rad = 0.5 * (out.rate_rad_s[i] + out.rate_rad_s[i - 1]) * (tr.t_s[i] - tr.t_s[i - 1]);
    out.turns[i] = out.turns[i - 1] + d_rad / (2.0 * std::numbers::pi);
  }
  return out;
}

bool outside_at(const SpinTrace& tr, std::size_t i) { return !tr.outside_data.empty() && tr.outside_data[i] != 0; }

// Seconds of [t0, t1] outside the data, each sample counting until the next.
double outside_s(const SpinTrace& tr, double t0, double t1) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < tr.t_s.size() && !tr.outside_data.empty(); ++i) {
    if (!outside_at(tr, i)) continue;
    sum += std::max(0.0, std::min(t1, tr.t_s[i + 1]) - std::max(t0, tr.t_s[i]));
  }
  return sum;
}

PhaseMetrics phase_metrics(const std::string& name, const SpinTrace& tr, const Turning& tu, double t0, double t1) {
  PhaseMetrics p;
  p.name = name;
  p.start_s = t0;
  p.end_s = t1;
  const auto& t = tr.t_s;
  p.turns = at(t, tu.turns, t1) - at(t, tu.turns, t0);
  p.height_loss_m = at(t, tr.altitude_m, t0) - at(t, tr.altitude_m, t1);
  const double duration = t1 - t0;
  p.mean_turn_rate_deg_s = duration > 0.0 ? p.turns * 360.0 / duration : 0.0;
  // A fraction of a turn gives no meaningful "per turn".
  if (std::abs(p.turns) >= 0.25) {
    p.seconds_per_turn = duration / std::abs(p.turns);
    p.height_loss_per_turn_m = p.height_loss_m / std::abs(p.turns);
  }
  const auto i0 = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0) - t.begin());
  auto i1 = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t1) - t.begin());
  i1 = i1 == 0 ? 0 : i1 - 1;
  if (i1 < i0) i1 = i0;
  p.alpha_deg = oscillation(t, tr.alpha_deg, i0, i1);
  p.beta_deg = oscillation(t, tr.beta_deg, i0, i1);
  p.theta_deg = oscillation(t, tr.theta_deg, i0, i1);
  p.phi_deg = oscillation(t, tr.phi_deg, i0, i1);
  p.velocity_m_s = oscillation(t, tr.velocity_m_s, i0, i1);
  std::vector<double> rate_deg_s(tu.rate_rad_s.size());
  for (std::size_t i = 0; i < rate_deg_s.size(); ++i) rate_deg_s[i] = tu.rate_rad_s[i] * deg_per_rad;
  p.turn_rate_deg_s = oscillation(t, rate_deg_s, i0, i1);
  if (!tr.aoa_units.empty()) p.aoa_units = oscillation(t, tr.aoa_units, i0, i1);
  if (!tr.ias_kt.empty()) p.ias_kt = oscillation(t, tr.ias_kt, i0, i1);
  if (!tr.turn_needle.empty()) p.turn_needle = oscillation(t, tr.turn_needle, i0, i1);
  if (!tr.load_factor.empty()) p.load_factor = oscillation(t, tr.load_factor, i0, i1);
  p.outside_s = outside_s(tr, t0, t1);
  p.beyond_data = p.outside_s > 0.5 * duration;
  return p;
}

// The start of the first run of `min_turns` turns whose periods agree within the
// tolerance, turns counted in the spin's own sense up to `until`.
std::optional<double> developed_start(const SpinMetricsInputs& in, const Turning& tu, double until) {
  const auto& t = in.trace.t_s;
  const double sense = at(t, tu.turns, until) >= 0.0 ? 1.0 : -1.0;
  std::vector<double> own(tu.turns.size());
  for (std::size_t i = 0; i < own.size(); ++i) own[i] = sense * tu.turns[i];
  std::vector<double> ends = {t.front()};  // the times whole turns are completed
  for (int k = 1;; ++k) {
    const auto c = first_reaching(t, own, static_cast<double>(k), ends.back());
    if (!c || *c > until) break;
    ends.push_back(*c);
  }
  const auto m = static_cast<std::size_t>(std::max(1, in.developed_min_turns));
  for (std::size_t k = 1; k + m <= ends.size(); ++k) {
    double mean = 0.0;
    for (std::size_t j = k; j < k + m; ++j) mean += ends[j] - ends[j - 1];
    mean /= static_cast<double>(m);
    bool steady = true;
    for (std::size_t j = k; j < k + m; ++j) {
      steady = steady && std::abs((ends[j] - ends[j - 1]) - mean) <= in.developed_tolerance * mean;
    }
    if (steady) return ends[k - 1];
  }
  return std::nullopt;
}

}  // namespace

std::string_view spin_kind_name(SpinKind k) {
  constexpr EnumNames<SpinKind, 4> names{{{{SpinKind::none, "none"},
                                           {SpinKind::steady, "steady"},
                                           {SpinKind::oscillatory, "oscillatory"},
                                           {SpinKind::beyond_data, "beyond_data"}}}};
  return names.name(k);
}

double vertical_turn_rate_rad_s(double phi_rad, double theta_rad, double p, double q, double r) {
  // The earth's down axis in body axes is (−sinθ, sinφ cosθ, cosφ cosθ).
  return -std::sin(theta_rad) * p + std::sin(phi_rad) * std::cos(theta_rad) * q +
         std::cos(phi_rad) * std::cos(theta_rad) * r;
}

const PhaseMetrics* SpinMetrics::phase(const std::string& name) const {
  for (const auto& p : phases) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

namespace {

// When the turn rate in the spin's sense fell below the threshold after `from` and
// stayed there for the hold time, inside the data all along: the recovery.
std::optional<double> recovered_at(const SpinMetricsInputs& in, const Turning& tu, double from) {
  const auto& tr = in.trace;
  const auto& t = tr.t_s;
  // The turn rate in the spin's own sense: recovered once it falls below the
  // threshold, which a rate that reverses (a spin the other way) does as well.
  const double sense = at(t, tu.turns, from) >= 0.0 ? 1.0 : -1.0;
  const double below = in.recovered_below_deg_s * rad_per_deg;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] <= from || sense * tu.rate_rad_s[i] >= below || outside_at(tr, i)) continue;
    // Where the rate crossed the threshold between the samples.
    const double a = sense * tu.rate_rad_s[i - 1];
    const double b = sense * tu.rate_rad_s[i];
    const double f = a > below ? (a - below) / (a - b) : 0.0;
    // Coming back into the data with the rate already down: from the first sample inside.
    const double crossed = outside_at(tr, i - 1) ? t[i] : std::max(from, t[i - 1] + f * (t[i] - t[i - 1]));
    // A dip of an oscillating spin is not a recovery: the rate must stay down, and
    // a rate read off held table edges is no evidence that it does.
    std::size_t j = i;
    while (j < t.size() && t[j] < crossed + in.recovered_hold_s && sense * tu.rate_rad_s[j] < below &&
           !outside_at(tr, j))
      ++j;
    if (j < t.size() && t[j] >= crossed + in.recovered_hold_s) return crossed;
  }
  return std::nullopt;
}

// The end of a roll in [t0, t1]: after the last time the wings were past inverted
// (|φ| > 150°), the first time they are back within 10° of level.
std::optional<double> last_inverted(const SpinTrace& tr, double t0, double t1) {
  std::optional<std::size_t> last;
  for (std::size_t i = 0; i < tr.t_s.size() && tr.t_s[i] <= t1; ++i) {
    if (tr.t_s[i] >= t0 && std::abs(tr.phi_deg[i]) > 150.0) last = i;
  }
  if (!last) return std::nullopt;
  for (std::size_t i = *last; i < tr.t_s.size() && tr.t_s[i] <= t1; ++i) {
    if (std::abs(tr.phi_deg[i]) < 10.0) return tr.t_s[i];
  }
  return std::nullopt;
}

// The first time after `from` the nose is at or above the horizon.
std::optional<double> first_level(const SpinTrace& tr, double from) {
  for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
    if (tr.t_s[i] > from && tr.theta_deg[i] >= 0.0) return tr.t_s[i];
  }
  return std::nullopt;
}

}  // namespace

SpinMetrics spin_metrics(const SpinMetricsInputs& in) {
  const auto& tr = in.trace;
  check(tr);
  const auto tu = turning(tr);
  const double t_begin = tr.t_s.front();
  const double t_end = tr.t_s.back();
  const double spin_end = in.recovery_start_s ? std::clamp(*in.recovery_start_s, t_begin, t_end) : t_end;

  SpinMetrics out;
  out.duration_s = t_end - t_begin;
  out.outside_s = outside_s(tr, t_begin, t_end);
  const auto developed = developed_start(in, tu, spin_end);
  const double entry_end = developed.value_or(spin_end);
  if (entry_end > t_begin) {
    out.phases.push_back(phase_metrics("entry", tr, tu, t_begin, entry_end));
    if (!developed && out.phases.back().beyond_data) out.kind = SpinKind::beyond_data;
    if (const auto rolled = last_inverted(tr, t_begin, entry_end); rolled && *rolled < entry_end) {
      out.phases.push_back(phase_metrics("incipient", tr, tu, *rolled, entry_end));
    }
  }
  if (developed && spin_end > *developed) {
    out.phases.push_back(phase_metrics("developed", tr, tu, *developed, spin_end));
    const auto& d = out.phases.back();
    out.kind = d.beyond_data                                           ? SpinKind::beyond_data
               : d.alpha_deg.amplitude < in.steady_alpha_amplitude_deg ? SpinKind::steady
                                                                       : SpinKind::oscillatory;
  }
  if (in.recovery_start_s && *in.recovery_start_s < t_end) {
    const double rs = spin_end;
    const std::optional<double> done = recovered_at(in, tu, rs);
    out.phases.push_back(phase_metrics("recovery", tr, tu, rs, done.value_or(t_end)));
    if (done) {
      out.recovered_at_s = done;
      out.turns_to_recover = std::abs(out.phases.back().turns);
      out.height_to_recover_m = out.phases.back().height_loss_m;
      out.seconds_to_recover = *done - rs;
      if (const auto level = first_level(tr, *done)) {
        out.phases.push_back(phase_metrics("pullout", tr, tu, *done, *level));
        out.height_to_level_m = at(tr.t_s, tr.altitude_m, rs) - at(tr.t_s, tr.altitude_m, *level);
      }
    }
  }
  return out;
}

}  // namespace rotary::analysis

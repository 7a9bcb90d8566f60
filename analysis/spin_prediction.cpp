#include "analysis/spin_prediction.hpp"

#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "analysis/atmosphere.hpp"

namespace rotary::analysis {
namespace {

constexpr double deg = std::numbers::pi / 180.0;
constexpr double g0 = 9.80665;

// One tested condition with what the method uses, moments about the cg.
struct Sample {
  double omega = 0.0;
  double cm = 0.0;
  double cl = 0.0;
  double cn = 0.0;
  double c_lift = 0.0;
  double c_drag = 0.0;
};

Sample lerp(const Sample& a, const Sample& b, double t) {
  const auto mix = [t](double x, double y) { return x + t * (y - x); };
  return {mix(a.omega, b.omega), mix(a.cm, b.cm),         mix(a.cl, b.cl),
          mix(a.cn, b.cn),       mix(a.c_lift, b.c_lift), mix(a.c_drag, b.c_drag)};
}

using Column = std::vector<Sample>;                       // one (α, β), by Ω̄ ascending
using Grid = std::map<double, std::map<double, Column>>;  // α → β → column

// Repeated points are averaged; keys are rounded so that 10 and 10.0000000001 are one.
double key(double v) { return std::round(v * 1e6) / 1e6; }

Grid build_grid(const SpinPredictionInputs& in, std::size_t& distinct) {
  const auto& ref = in.reference;
  // Positions are fractions of c̄ aft of the leading edge: Δ > 0 is a cg aft of the MRC.
  const double delta = in.mass_case.cg_x_frac_chord - ref.mrc_x_frac_chord;
  struct Keyed {
    double a, b;
    Sample s;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(in.points.size());
  for (const auto& p : in.points) {
    const auto& c = p.coefficients;
    keyed.push_back({key(p.alpha_deg),
                     key(p.beta_deg),
                     {key(p.omega_b_2v), c.cm - delta * c.cz, c.cl, c.cn + delta * (ref.chord_m / ref.span_m) * c.cy,
                      p.lift_drag.c_lift, p.lift_drag.c_drag}});
  }
  // Sorted, equal conditions are neighbours; a stable sort keeps the sums the same
  // whatever the order in which the points came.
  std::stable_sort(keyed.begin(), keyed.end(), [](const Keyed& x, const Keyed& y) {
    if (x.a != y.a) return x.a < y.a;
    if (x.b != y.b) return x.b < y.b;
    return x.s.omega < y.s.omega;
  });
  Grid g;
  distinct = 0;
  Column* column = nullptr;
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i + 1;
    Sample sum = keyed[i].s;
    while (j < keyed.size() && keyed[j].a == keyed[i].a && keyed[j].b == keyed[i].b &&
           keyed[j].s.omega == keyed[i].s.omega) {
      const auto& t = keyed[j].s;
      sum.cm += t.cm;
      sum.cl += t.cl;
      sum.cn += t.cn;
      sum.c_lift += t.c_lift;
      sum.c_drag += t.c_drag;
      ++j;
    }
    const double n = static_cast<double>(j - i);
    sum.cm /= n;
    sum.cl /= n;
    sum.cn /= n;
    sum.c_lift /= n;
    sum.c_drag /= n;
    if (i == 0 || keyed[i].a != keyed[i - 1].a || keyed[i].b != keyed[i - 1].b) column = &g[keyed[i].a][keyed[i].b];
    column->push_back(sum);
    ++distinct;
    i = j;
  }
  return g;
}

struct Physics {
  double rho, span, area, chord, mass, ix, iy, iz, km, kl;

  [[nodiscard]] double sigma(double omega, double c_lift) const {
    return std::atan(rho * area * span * c_lift / (4.0 * mass * omega));
  }
  // cos(σ+β) and sin(σ+β) without the trigonometric functions: tan σ is known.
  [[nodiscard]] std::pair<double, double> sigma_beta(double b, double w, double c_lift) const {
    const double x = rho * area * span * c_lift / (4.0 * mass * w);
    const double cs = 1.0 / std::sqrt(1.0 + x * x);
    const double ss = x * cs;
    const double cb = std::cos(b);
    const double sb = std::sin(b);
    return {cs * cb - ss * sb, ss * cb + cs * sb};
  }
  [[nodiscard]] double cm_i(double a, double b, double w, double c_lift) const {
    return cm_i_fast(std::sin(2.0 * a), std::cos(b), std::sin(b), w, c_lift);
  }
  // With sin 2α, cos β and sin β of the column given: the pitch root evaluates this often.
  [[nodiscard]] double cm_i_fast(double s2a, double cb, double sb, double w, double c_lift) const {
    if (w == 0.0) return 0.0;
    const double x = rho * area * span * c_lift / (4.0 * mass * w);
    const double cs = 1.0 / std::sqrt(1.0 + x * x);
    const double c = cs * cb - x * cs * sb;
    return km * w * w * (ix - iz) * s2a * c * c;
  }
  [[nodiscard]] double cl_i(double a, double b, double w, double c_lift) const {
    if (w == 0.0) return 0.0;
    const auto [c, s] = sigma_beta(b, w, c_lift);
    return kl * w * w * (iz - iy) * std::sin(a) * 2.0 * s * c;
  }
  [[nodiscard]] double cn_i(double a, double b, double w, double c_lift) const {
    if (w == 0.0) return 0.0;
    const auto [c, s] = sigma_beta(b, w, c_lift);
    return kl * w * w * (iy - ix) * std::cos(a) * 2.0 * s * c;
  }
};

// Pitch equilibrium on one (α, β) column: the first root out from Ω̄ = 0 of
// Cm(Ω̄) − Cm_i(Ω̄), Cm and CL linear between tested rates.
struct PitchRoot {
  Sample at;        // coefficients at the root
  double lo = 0.0;  // the tested rates around it
  double hi = 0.0;
};

std::optional<PitchRoot> pitch_root(const Physics& ph, double a_deg, double b_deg, const Column& c, double sign) {
  // The column is sorted by Ω̄: walk out from the smallest |Ω̄| of this direction.
  const auto n = static_cast<std::ptrdiff_t>(c.size());
  std::ptrdiff_t start = 0;
  while (start < n && c[static_cast<std::size_t>(start)].omega < 0.0) ++start;  // first Ω̄ ≥ 0
  if (sign < 0.0) {
    start = start < n && c[static_cast<std::size_t>(start)].omega == 0.0 ? start : start - 1;
  }
  const double s2a = std::sin(2.0 * a_deg * deg);
  const double cb = std::cos(b_deg * deg);
  const double sb = std::sin(b_deg * deg);
  const auto f = [&](const Sample& s) { return s.cm - ph.cm_i_fast(s2a, cb, sb, s.omega, s.c_lift); };
  const std::ptrdiff_t step = sign > 0.0 ? 1 : -1;
  for (std::ptrdiff_t i = start; i >= 0 && i + step >= 0 && i + step < n; i += step) {
    const Sample& s0 = c[static_cast<std::size_t>(i)];
    const Sample& s1 = c[static_cast<std::size_t>(i + step)];
    const double f0 = f(s0);
    const double f1 = f(s1);
    if (f0 == 0.0 && s0.omega != 0.0) return PitchRoot{s0, s0.omega, s0.omega};
    if (f0 * f1 > 0.0 || (f0 == 0.0 && f1 == 0.0)) continue;
    const auto at = [&](double t) { return lerp(s0, s1, t); };
    const auto ft = [&](double t) { return f(at(t)); };
    boost::uintmax_t iterations = 60;
    const auto [t0, t1] = boost::math::tools::toms748_solve(ft, 0.0, 1.0, f0, f1,
                                                            boost::math::tools::eps_tolerance<double>(22), iterations);
    return PitchRoot{at(0.5 * (t0 + t1)), s0.omega, s1.omega};
  }
  return std::nullopt;
}

struct RollEquilibrium {
  double beta_deg = 0.0;
  Sample at;
  std::array<double, 2> betas{};
  std::array<PitchRoot, 2> pitch{};
};

SpinMode make_mode(const Physics& ph, SpinDirection dir, double alpha_deg, double beta_deg, const Sample& s) {
  SpinMode m;
  m.direction = dir;
  m.alpha_deg = alpha_deg;
  m.beta_deg = beta_deg;
  m.omega_b_2v = s.omega;
  m.c_lift = s.c_lift;
  m.c_drag = s.c_drag;
  if (s.c_drag > 0.0) m.velocity_m_s = std::sqrt(2.0 * ph.mass * g0 / (ph.rho * ph.area * s.c_drag));
  m.rate_rad_s = 2.0 * m.velocity_m_s * s.omega / ph.span;
  m.rate_rpm = m.rate_rad_s * 60.0 / (2.0 * std::numbers::pi);
  const double sigma = ph.sigma(s.omega, s.c_lift);
  m.sigma_deg = sigma / deg;
  m.radius_m = m.rate_rad_s != 0.0 ? std::abs(m.velocity_m_s * std::tan(sigma) / m.rate_rad_s) : 0.0;
  m.turn_period_s = m.rate_rad_s != 0.0 ? 2.0 * std::numbers::pi / std::abs(m.rate_rad_s) : 0.0;
  m.descent_rate_m_s = m.velocity_m_s * std::cos(sigma);
  m.height_loss_per_turn_m = m.descent_rate_m_s * m.turn_period_s;
  return m;
}

void predict_direction(const Physics& ph, const Grid& grid, SpinDirection dir, SpinPrediction& out) {
  const double sign = dir == SpinDirection::right ? 1.0 : -1.0;
  SpinCurves& curves = dir == SpinDirection::right ? out.right : out.left;
  std::map<double, SpinCurves::Fig3> fig3;
  std::vector<std::pair<double, RollEquilibrium>> equilibria;  // by α
  for (const auto& [alpha, betas] : grid) {
    const double a = alpha * deg;
    // Fig. 2 at the β nearest zero.
    const auto nearest = std::min_element(
        betas.begin(), betas.end(), [](const auto& x, const auto& y) { return std::abs(x.first) < std::abs(y.first); });
    SpinCurves::Fig2 f2;
    f2.alpha_deg = alpha;
    f2.beta_deg = nearest->first;
    for (const auto& s : nearest->second) {
      if (s.omega * sign < 0.0) continue;
      f2.omega_b_2v.push_back(s.omega);
      f2.cm_aero.push_back(s.cm);
      f2.cm_inertial.push_back(ph.cm_i(a, nearest->first * deg, s.omega, s.c_lift));
    }
    curves.fig2.push_back(std::move(f2));

    // Pitch, then roll over the tested β in order.
    SpinCurves::Fig4 f4;
    f4.alpha_deg = alpha;
    std::vector<std::pair<double, std::optional<PitchRoot>>> pitch;
    for (const auto& [beta, column] : betas) {
      auto root = pitch_root(ph, alpha, beta, column, sign);
      if (root) {
        auto& f3 = fig3[beta];
        f3.beta_deg = beta;
        f3.alpha_deg.push_back(alpha);
        f3.omega_b_2v.push_back(root->at.omega);
        f4.beta_deg.push_back(beta);
        f4.cl_aero.push_back(root->at.cl);
        f4.cl_inertial.push_back(ph.cl_i(a, beta * deg, root->at.omega, root->at.c_lift));
      }
      pitch.emplace_back(beta, root);
    }
    curves.fig4.push_back(f4);
    const auto g = [&](double beta, const PitchRoot& r) {
      return r.at.cl - ph.cl_i(a, beta * deg, r.at.omega, r.at.c_lift);
    };
    std::vector<RollEquilibrium> roots;
    for (std::size_t i = 0; i + 1 < pitch.size(); ++i) {
      if (!pitch[i].second || !pitch[i + 1].second) continue;  // a gap: no interpolation across it
      const double g0v = g(pitch[i].first, *pitch[i].second);
      const double g1v = g(pitch[i + 1].first, *pitch[i + 1].second);
      if (g0v * g1v > 0.0 || (g0v == 0.0 && g1v == 0.0) || (g1v == 0.0 && i + 2 < pitch.size())) continue;
      const double t = g0v == g1v ? 0.0 : g0v / (g0v - g1v);
      RollEquilibrium e;
      e.beta_deg = pitch[i].first + t * (pitch[i + 1].first - pitch[i].first);
      e.at = lerp(pitch[i].second->at, pitch[i + 1].second->at, t);
      e.betas = {pitch[i].first, pitch[i + 1].first};
      e.pitch = {*pitch[i].second, *pitch[i + 1].second};
      roots.push_back(e);
    }
    if (roots.empty()) continue;
    // Several roll roots at one α: the one nearest β = 0 is the spin's (as the
    // paper reads Fig. 4); the others are noted.
    const auto best = std::min_element(roots.begin(), roots.end(), [](const auto& x, const auto& y) {
      return std::abs(x.beta_deg) < std::abs(y.beta_deg);
    });
    if (roots.size() > 1) {
      std::string others;
      for (const auto& r : roots) {
        if (&r != &*best) others += (others.empty() ? "" : ", ") + std::to_string(r.beta_deg);
      }
      out.notes.push_back(std::string(direction_name(dir)) + " spin, α " + std::to_string(alpha) +
                          "°: " + std::to_string(roots.size()) + " roll equilibria; kept β " +
                          std::to_string(best->beta_deg) + "°, also at β " + others);
    }
    equilibria.emplace_back(alpha, *best);
    curves.equilibria.push_back({alpha, best->beta_deg, best->at.omega, best->at.cn,
                                 ph.cn_i(a, best->beta_deg * deg, best->at.omega, best->at.c_lift)});
  }
  for (auto& [beta, f3] : fig3) curves.fig3.push_back(std::move(f3));

  // Yaw: crossings of Cn and Cn_i between neighbouring tested α.
  const auto alphas = [&] {
    std::vector<double> v;
    for (const auto& [alpha, betas] : grid) v.push_back(alpha);
    return v;
  }();
  const auto h = [](const SpinCurves::Equilibrium& e) { return e.cn_aero - e.cn_inertial; };
  const auto& eq = curves.equilibria;
  for (std::size_t i = 0; i + 1 < eq.size(); ++i) {
    const auto pos0 = std::find(alphas.begin(), alphas.end(), eq[i].alpha_deg);
    if (pos0 + 1 == alphas.end() || *(pos0 + 1) != eq[i + 1].alpha_deg) continue;  // not neighbours in the grid
    const double h0 = h(eq[i]);
    const double h1 = h(eq[i + 1]);
    if (h0 * h1 > 0.0 || (h0 == 0.0 && h1 == 0.0) || (h1 == 0.0 && i + 2 < eq.size())) continue;
    const double t = h0 == h1 ? 0.0 : h0 / (h0 - h1);
    const double alpha = eq[i].alpha_deg + t * (eq[i + 1].alpha_deg - eq[i].alpha_deg);
    const auto& e0 = equilibria[i].second;
    const auto& e1 = equilibria[i + 1].second;
    const Sample s = lerp(e0.at, e1.at, t);
    SpinMode m = make_mode(ph, dir, alpha, e0.beta_deg + t * (e1.beta_deg - e0.beta_deg), s);
    m.slope_per_deg = sign * (h1 - h0) / (eq[i + 1].alpha_deg - eq[i].alpha_deg);
    m.stable = m.slope_per_deg < 0.0;
    for (const auto* e : {&e0, &e1}) {
      const double a_deg = e == &e0 ? eq[i].alpha_deg : eq[i + 1].alpha_deg;
      for (std::size_t k = 0; k < 2; ++k) {
        m.bracket.push_back({a_deg, e->betas[k], e->pitch[k].lo});
        if (e->pitch[k].hi != e->pitch[k].lo) m.bracket.push_back({a_deg, e->betas[k], e->pitch[k].hi});
      }
    }
    out.modes.push_back(std::move(m));
  }
}

}  // namespace

const char* direction_name(SpinDirection d) { return d == SpinDirection::right ? "right" : "left"; }

SpinPrediction predict_spins(const SpinPredictionInputs& in) {
  SpinPrediction out;
  const Grid grid = build_grid(in, out.points_used);
  const auto& ref = in.reference;
  const auto& mc = in.mass_case;
  const double rho = isa(mc.altitude_m).density_kg_m3;
  out.density_kg_m3 = rho;
  const Physics ph{rho,
                   ref.span_m,
                   ref.area_m2,
                   ref.chord_m,
                   mc.mass_kg,
                   mc.ixx_kg_m2,
                   mc.iyy_kg_m2,
                   mc.izz_kg_m2,
                   4.0 / (rho * ref.area_m2 * ref.chord_m * ref.span_m * ref.span_m),
                   4.0 / (rho * ref.area_m2 * ref.span_m * ref.span_m * ref.span_m)};
  predict_direction(ph, grid, SpinDirection::right, out);
  predict_direction(ph, grid, SpinDirection::left, out);
  return out;
}

}  // namespace rotary::analysis

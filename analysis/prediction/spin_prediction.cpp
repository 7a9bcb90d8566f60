#include "analysis/prediction/spin_prediction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <utility>

#include "analysis/aircraft/units.hpp"
#include "analysis/atmosphere/atmosphere.hpp"
#include "analysis/prediction/spin_grid.hpp"

namespace rotary::analysis {
namespace {

using spin::Column;
using spin::Grid;
using spin::Row;
using spin::Sample;

constexpr double g0 = 9.80665;

struct Physics {
  double rho, span, area, chord, mass, ix, iy, iz, km, kl;
  double k;  // tan σ = k CL/Ω̄

  [[nodiscard]] double sigma(double omega, double c_lift) const {
    return std::atan(rho * area * span * c_lift / (4.0 * mass * omega));
  }
  // (Ω̄, k CL) points along σ (σ + π where Ω̄ < 0); turned by β it is (n, m), along
  // σ + β, of squared length d. So cos²(σ+β) = n²/d and sin 2(σ+β) = 2nm/d: no
  // trigonometric function, no square root, one division per inertial term.
  struct Turned {
    double n, m, d;
  };
  [[nodiscard]] Turned turned(double cb, double sb, double w, double c_lift) const {
    const double y = k * c_lift;
    return {w * cb - y * sb, w * sb + y * cb, w * w + y * y};
  }
  // With sin 2α, cos β and sin β of the column given: the pitch root evaluates this often.
  [[nodiscard]] double cm_i(double s2a, double cb, double sb, double w, double c_lift) const {
    if (w == 0.0) return 0.0;
    const auto [n, m, d] = turned(cb, sb, w, c_lift);
    return km * (ix - iz) * s2a * w * w * n * n / d;
  }
  [[nodiscard]] double cl_i(double sin_a, double cb, double sb, double w, double c_lift) const {
    if (w == 0.0) return 0.0;
    const auto [n, m, d] = turned(cb, sb, w, c_lift);
    return kl * (iz - iy) * sin_a * w * w * 2.0 * n * m / d;
  }
  [[nodiscard]] double cn_i(double cos_a, double b, double w, double c_lift) const {
    if (w == 0.0) return 0.0;
    const auto [n, m, d] = turned(std::cos(b), std::sin(b), w, c_lift);
    return kl * (iy - ix) * cos_a * w * w * 2.0 * n * m / d;
  }
};

// Pitch equilibrium on one (α, β) column: the first root out from Ω̄ = 0 of
// f = Cm − Cm_i, with f taken at the tested rates and linear between them — the
// paper's graphical method read off the plotted points, and the convention of the
// independent implementation behind docs/DESIGN.md's worked example. (Evaluating
// Cm_i exactly at rates between the tested ones, which grows as Ω̄², moves a root
// by up to 0.007 in Ω̄ where the tested rates are 0.15 apart, 0.3° in the spin's α.)
// The coefficients at the root are interpolated at the same fraction of the segment.
struct PitchRoot {
  Sample at;        // coefficients at the root
  double lo = 0.0;  // the tested rates around it
  double hi = 0.0;
};

std::optional<PitchRoot> pitch_root(const Physics& ph, const Row& row, const Column& col, std::span<const Sample> c,
                                    double sign) {
  // The column is sorted by Ω̄: walk out from the smallest |Ω̄| of this direction.
  const auto n = static_cast<std::ptrdiff_t>(c.size());
  std::ptrdiff_t start = 0;
  while (start < n && c[static_cast<std::size_t>(start)].omega < 0.0) ++start;  // first Ω̄ ≥ 0
  if (sign < 0.0) {
    start = start < n && c[static_cast<std::size_t>(start)].omega == 0.0 ? start : start - 1;
  }
  const auto f = [&](const Sample& s) { return s.cm - ph.cm_i(row.sin_2a, col.cos_b, col.sin_b, s.omega, s.c_lift); };
  const std::ptrdiff_t step = sign > 0.0 ? 1 : -1;
  double f_next = 0.0;  // f at the far end of the previous segment: each tested point is evaluated once
  for (std::ptrdiff_t i = start; i >= 0 && i + step >= 0 && i + step < n; i += step) {
    const Sample& s0 = c[static_cast<std::size_t>(i)];
    const Sample& s1 = c[static_cast<std::size_t>(i + step)];
    const double f0 = i == start ? f(s0) : f_next;
    const double f1 = f_next = f(s1);
    if (f0 == 0.0 && s0.omega != 0.0) return PitchRoot{s0, s0.omega, s0.omega};
    if (f0 * f1 > 0.0 || (f0 == 0.0 && f1 == 0.0)) continue;
    // A zero at an end is the root itself (f0 = 0 only at Ω̄ = 0 here).
    const double t = f0 == 0.0 ? 0.0 : f1 == 0.0 ? 1.0 : f0 / (f0 - f1);
    return PitchRoot{lerp(s0, s1, t), s0.omega, s1.omega};
  }
  return std::nullopt;
}

// The pitch root of one column of a row, with Cl − Cl_i there (the roll function).
struct PitchAtBeta {
  double beta_deg = 0.0;
  std::optional<PitchRoot> root;
  double cl_inertial = 0.0;
  double g = 0.0;
};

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
  m.sigma_deg = sigma / rad_per_deg;
  m.radius_m = m.rate_rad_s != 0.0 ? std::abs(m.velocity_m_s * std::tan(sigma) / m.rate_rad_s) : 0.0;
  m.turn_period_s = m.rate_rad_s != 0.0 ? 2.0 * std::numbers::pi / std::abs(m.rate_rad_s) : 0.0;
  m.descent_rate_m_s = m.velocity_m_s * std::cos(sigma);
  m.height_loss_per_turn_m = m.descent_rate_m_s * m.turn_period_s;
  return m;
}

// Fig. 2 at the β nearest zero.
SpinCurves::Fig2 fig2_curve(const Physics& ph, const Grid& grid, const Row& row, double sign) {
  const Column& col = grid.columns[row.nearest];
  SpinCurves::Fig2 f2;
  f2.alpha_deg = row.alpha_deg;
  f2.beta_deg = col.beta_deg;
  const auto samples = grid.samples_of(col);
  f2.omega_b_2v.reserve(samples.size());
  f2.cm_aero.reserve(samples.size());
  f2.cm_inertial.reserve(samples.size());
  for (const auto& s : samples) {
    if (s.omega * sign < 0.0) continue;
    f2.omega_b_2v.push_back(s.omega);
    f2.cm_aero.push_back(s.cm);
    f2.cm_inertial.push_back(ph.cm_i(row.sin_2a, col.cos_b, col.sin_b, s.omega, s.c_lift));
  }
  return f2;
}

// Pitch over the row's tested β in order, with the Fig. 3 and Fig. 4 points.
void pitch_over_row(const Physics& ph, const Grid& grid, const Row& row, double sign, SpinCurves& curves,
                    std::vector<SpinCurves::Fig3>& fig3, std::vector<PitchAtBeta>& pitch) {
  const auto columns = grid.columns_of(row);
  pitch.clear();
  SpinCurves::Fig4 f4;
  f4.alpha_deg = row.alpha_deg;
  f4.beta_deg.reserve(columns.size());
  f4.cl_aero.reserve(columns.size());
  f4.cl_inertial.reserve(columns.size());
  for (const auto& col : columns) {
    PitchAtBeta p{col.beta_deg, pitch_root(ph, row, col, grid.samples_of(col), sign)};
    if (p.root) {
      const Sample& at = p.root->at;
      p.cl_inertial = ph.cl_i(row.sin_a, col.cos_b, col.sin_b, at.omega, at.c_lift);
      p.g = at.cl - p.cl_inertial;
      auto& f3 = fig3[col.beta_index];
      if (f3.alpha_deg.empty()) {
        f3.beta_deg = col.beta_deg;
        f3.alpha_deg.reserve(grid.rows.size());
        f3.omega_b_2v.reserve(grid.rows.size());
      }
      f3.alpha_deg.push_back(row.alpha_deg);
      f3.omega_b_2v.push_back(at.omega);
      f4.beta_deg.push_back(col.beta_deg);
      f4.cl_aero.push_back(at.cl);
      f4.cl_inertial.push_back(p.cl_inertial);
    }
    pitch.push_back(p);
  }
  curves.fig4.push_back(std::move(f4));
}

// Roll: β where Cl − Cl_i changes sign between neighbouring tested β, Cl linear
// between them (closed form).
void roll_roots(const std::vector<PitchAtBeta>& pitch, std::vector<RollEquilibrium>& roots) {
  roots.clear();
  for (std::size_t i = 0; i + 1 < pitch.size(); ++i) {
    const auto& p0 = pitch[i];
    const auto& p1 = pitch[i + 1];
    if (!p0.root || !p1.root) continue;  // a gap: no interpolation across it
    if (p0.g * p1.g > 0.0 || (p0.g == 0.0 && p1.g == 0.0) || (p1.g == 0.0 && i + 2 < pitch.size())) continue;
    const double t = p0.g == p1.g ? 0.0 : p0.g / (p0.g - p1.g);
    RollEquilibrium e;
    e.beta_deg = p0.beta_deg + t * (p1.beta_deg - p0.beta_deg);
    e.at = lerp(p0.root->at, p1.root->at, t);
    e.betas = {p0.beta_deg, p1.beta_deg};
    e.pitch = {*p0.root, *p1.root};
    roots.push_back(e);
  }
}

// Several roll roots at one α: the one nearest β = 0 is the spin's (as the paper
// reads Fig. 4); the others are noted.
const RollEquilibrium& kept_roll_root(const std::vector<RollEquilibrium>& roots, SpinDirection dir, double alpha,
                                      std::vector<std::string>& notes) {
  const auto best = std::min_element(roots.begin(), roots.end(), [](const auto& x, const auto& y) {
    return std::abs(x.beta_deg) < std::abs(y.beta_deg);
  });
  if (roots.size() > 1) {
    std::string others;
    for (const auto& r : roots) {
      if (&r != &*best) others += (others.empty() ? "" : ", ") + std::to_string(r.beta_deg);
    }
    notes.push_back(std::string(direction_name(dir)) + " spin, α " + std::to_string(alpha) +
                    "°: " + std::to_string(roots.size()) + " roll equilibria; kept β " +
                    std::to_string(best->beta_deg) + "°, also at β " + others);
  }
  return *best;
}

// A pitch-and-roll equilibrium at one tested α, with the row it is on.
struct RowEquilibrium {
  std::size_t row = 0;
  RollEquilibrium roll;
};

// Yaw: crossings of Cn and Cn_i between neighbouring tested α, Cn linear between them.
void yaw_modes(const Physics& ph, const std::vector<RowEquilibrium>& equilibria, const SpinCurves& curves,
               SpinDirection dir, double sign, std::vector<SpinMode>& modes) {
  const auto h = [](const SpinCurves::Equilibrium& e) { return e.cn_aero - e.cn_inertial; };
  const auto& eq = curves.equilibria;
  for (std::size_t i = 0; i + 1 < eq.size(); ++i) {
    if (equilibria[i].row + 1 != equilibria[i + 1].row) continue;  // not neighbours in the grid
    const double h0 = h(eq[i]);
    const double h1 = h(eq[i + 1]);
    if (h0 * h1 > 0.0 || (h0 == 0.0 && h1 == 0.0) || (h1 == 0.0 && i + 2 < eq.size())) continue;
    const double t = h0 == h1 ? 0.0 : h0 / (h0 - h1);
    const double alpha = eq[i].alpha_deg + t * (eq[i + 1].alpha_deg - eq[i].alpha_deg);
    const auto& e0 = equilibria[i].roll;
    const auto& e1 = equilibria[i + 1].roll;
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
    modes.push_back(std::move(m));
  }
}

void predict_direction(const Physics& ph, const Grid& grid, SpinDirection dir, SpinPrediction& out) {
  const double sign = dir == SpinDirection::right ? 1.0 : -1.0;
  SpinCurves& curves = dir == SpinDirection::right ? out.right : out.left;
  curves.fig2.reserve(grid.rows.size());
  curves.fig4.reserve(grid.rows.size());
  curves.equilibria.reserve(grid.rows.size());
  std::vector<SpinCurves::Fig3> fig3(grid.betas.size());  // by β, as Grid::betas
  std::vector<RowEquilibrium> equilibria;                 // by α, as curves.equilibria
  equilibria.reserve(grid.rows.size());
  std::vector<PitchAtBeta> pitch;  // reused from row to row
  std::vector<RollEquilibrium> roots;
  for (std::size_t r = 0; r < grid.rows.size(); ++r) {
    const Row& row = grid.rows[r];
    curves.fig2.push_back(fig2_curve(ph, grid, row, sign));
    pitch_over_row(ph, grid, row, sign, curves, fig3, pitch);
    roll_roots(pitch, roots);
    if (roots.empty()) continue;
    const RollEquilibrium& best = kept_roll_root(roots, dir, row.alpha_deg, out.notes);
    equilibria.push_back({r, best});
    curves.equilibria.push_back({row.alpha_deg, best.beta_deg, best.at.omega, best.at.cn,
                                 ph.cn_i(row.cos_a, best.beta_deg * rad_per_deg, best.at.omega, best.at.c_lift)});
  }
  for (auto& f3 : fig3) {
    if (!f3.alpha_deg.empty()) curves.fig3.push_back(std::move(f3));
  }
  yaw_modes(ph, equilibria, curves, dir, sign, out.modes);
}

}  // namespace

const char* direction_name(SpinDirection d) { return d == SpinDirection::right ? "right" : "left"; }

SpinPrediction predict_spins(const SpinPredictionInputs& in) {
  SpinPrediction out;
  const Grid grid = spin::build_grid(in);
  out.points_used = grid.distinct;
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
                   4.0 / (rho * ref.area_m2 * ref.span_m * ref.span_m * ref.span_m),
                   rho * ref.area_m2 * ref.span_m / (4.0 * mc.mass_kg)};
  predict_direction(ph, grid, SpinDirection::right, out);
  predict_direction(ph, grid, SpinDirection::left, out);
  return out;
}

}  // namespace rotary::analysis

#include "analysis/aero/dataset_aero_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "analysis/text/number_text.hpp"

namespace rotary::analysis {
namespace {

// The build-up export's matching: α and β to 0.01°, Ω̄ to 1e-4.
struct Key {
  long long alpha = 0;
  long long beta = 0;
  long long omega = 0;
  auto operator<=>(const Key&) const = default;
};

Key key_of(const TestPoint& p) {
  return {std::llround(p.alpha_deg * 100.0), std::llround(p.beta_deg * 100.0), std::llround(p.omega_b_2v * 1e4)};
}

std::vector<long long> distinct(std::vector<long long> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::vector<double> scaled(const std::vector<long long>& keys, double unit) {
  std::vector<double> out;
  out.reserve(keys.size());
  for (const long long k : keys) out.push_back(static_cast<double>(k) * unit);
  return out;
}

std::string setting_text(const ControlSetting& c) {
  return "δe " + format_shortest(c.de_deg) + "°, δa " + format_shortest(c.da_deg) + "°, δr " +
         format_shortest(c.dr_deg) + "°";
}

ControlInterpolation interpolation_of(const std::vector<RotaryDataset>& datasets) {
  if (datasets.empty()) throw DatasetModelError("no datasets to build the aerodynamics from");
  std::vector<ControlSetting> settings;
  for (std::size_t i = 0; i < datasets.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const auto& a = datasets[j].controls;
      const auto& b = datasets[i].controls;
      if (std::hypot(a.de_deg - b.de_deg, a.da_deg - b.da_deg, a.dr_deg - b.dr_deg) < 1e-3) {
        throw DatasetModelError(datasets[j].label + " and " + datasets[i].label + " are both at " + setting_text(a) +
                                ": give one dataset per control setting");
      }
    }
    settings.push_back(datasets[i].controls);
  }
  try {
    return ControlInterpolation(settings);
  } catch (const ControlSpaceError& e) {
    throw DatasetModelError(e.what());
  }
}

}  // namespace

GridTable rotary_grid_of(const RotaryDataset& d) {
  if (d.points.empty()) throw DatasetModelError(d.label + " has no points");
  struct Sum {
    std::array<double, coefficient_count> total{};
    int count = 0;
  };
  std::map<Key, Sum> sums;
  for (const auto& p : d.points) {
    Sum& s = sums[key_of(p)];
    const auto c = p.coefficients.as_array();
    for (std::size_t k = 0; k < coefficient_count; ++k) s.total[k] += c[k];
    ++s.count;
  }
  std::vector<long long> alphas, betas, omegas;
  for (const auto& [k, s] : sums) {
    alphas.push_back(k.alpha);
    betas.push_back(k.beta);
    omegas.push_back(k.omega);
  }
  alphas = distinct(std::move(alphas));
  betas = distinct(std::move(betas));
  omegas = distinct(std::move(omegas));
  std::vector<double> values;
  values.reserve(alphas.size() * betas.size() * omegas.size() * coefficient_count);
  for (const long long a : alphas) {
    for (const long long b : betas) {
      for (const long long w : omegas) {
        const auto it = sums.find({a, b, w});
        if (it == sums.end()) {
          throw DatasetModelError(d.label + " has no point at α " + format_shortest(static_cast<double>(a) * 0.01) +
                                  "°, β " + format_shortest(static_cast<double>(b) * 0.01) + "°, Ω̄ " +
                                  format_shortest(static_cast<double>(w) * 1e-4) +
                                  ": its points must fill the grid of " + std::to_string(alphas.size()) + " α × " +
                                  std::to_string(betas.size()) + " β × " + std::to_string(omegas.size()) +
                                  " Ω̄ it tested");
        }
        for (const double t : it->second.total) values.push_back(t / it->second.count);
      }
    }
  }
  return GridTable({scaled(alphas, 0.01), scaled(betas, 0.01), scaled(omegas, 1e-4)}, coefficient_count,
                   std::move(values));
}

DatasetAeroModel::DatasetAeroModel(DatasetAeroInputs in)
    : controls_(interpolation_of(in.datasets)), increments_(std::move(in.increments)) {
  grids_.reserve(in.datasets.size());
  for (const auto& d : in.datasets) grids_.push_back(rotary_grid_of(d));
}

BodyCoefficients DatasetAeroModel::coefficients(const FlowState& s) const {
  const ControlWeights w = controls_.weights(s.controls);
  const std::array<double, 3> x{s.alpha_deg, s.beta_deg, s.omega_b_2v};
  std::array<double, coefficient_count> sum = increments_.coefficients(s).as_array();
  std::array<double, coefficient_count> out{};
  for (std::size_t i = 0; i < w.count; ++i) {
    grids_[w.terms[i].index].evaluate(x, out);
    for (std::size_t k = 0; k < coefficient_count; ++k) sum[k] += w.terms[i].weight * out[k];
  }
  return BodyCoefficients::from_array(sum);
}

}  // namespace rotary::analysis

namespace rotary::analysis {

std::vector<TableEnvelope> DatasetAeroModel::envelope() const {
  TableEnvelope tables{
      "rotary datasets",
      {{FlowVariable::alpha_deg, 0.0, 0.0}, {FlowVariable::beta_deg, 0.0, 0.0}, {FlowVariable::omega_b_2v, 0.0, 0.0}},
      controls_};
  for (std::size_t d = 0; d < 3; ++d) {
    auto& range = tables.axes[d];
    range.lo = -std::numeric_limits<double>::infinity();
    range.hi = std::numeric_limits<double>::infinity();
    for (const auto& g : grids_) {
      range.lo = std::max(range.lo, g.axis(d).front());
      range.hi = std::min(range.hi, g.axis(d).back());
    }
    // Datasets that share no stretch of an axis: no state is inside them all but
    // the one value left (a blend there always leans on a table held at its edge).
    if (range.lo > range.hi) range.hi = range.lo;
  }
  std::vector<TableEnvelope> out{std::move(tables)};
  for (auto& e : increments_.envelope()) out.push_back(std::move(e));
  return out;
}

}  // namespace rotary::analysis

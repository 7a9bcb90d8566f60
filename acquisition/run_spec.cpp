#include "acquisition/run_spec.hpp"

#include <algorithm>
#include <mutex>
#include <set>
#include <stdexcept>

#include "analysis/aero/analytic_aircraft.hpp"
#include "analysis/aero/buildup_model.hpp"
#include "analysis/aero/gtm_t2_model.hpp"
#include "data/gtm_t2.hpp"

namespace rotary::acquisition {
namespace {

namespace json = boost::json;

json::array numbers(const std::vector<double>& v) {
  json::array a;
  for (double d : v) a.emplace_back(d);
  return a;
}

std::vector<double> numbers(const json::value& v) {
  std::vector<double> out;
  for (const auto& e : v.as_array()) out.push_back(e.to_number<double>());
  return out;
}

json::array vec3(const Vector3& v) { return {v.x(), v.y(), v.z()}; }

Vector3 vec3(const json::value& v) {
  const auto& a = v.as_array();
  if (a.size() != 3) throw std::invalid_argument("a position has three components");
  return {a[0].to_number<double>(), a[1].to_number<double>(), a[2].to_number<double>()};
}

json::array matrix(const Matrix6& m) {
  json::array rows;
  for (int i = 0; i < 6; ++i) {
    json::array r;
    for (int j = 0; j < 6; ++j) r.emplace_back(m(i, j));
    rows.push_back(std::move(r));
  }
  return rows;
}

Matrix6 matrix(const json::value& v) {
  const auto& rows = v.as_array();
  if (rows.size() != 6) throw std::invalid_argument("a balance matrix is 6 × 6");
  Matrix6 m;
  for (int i = 0; i < 6; ++i) {
    const auto& r = rows[static_cast<std::size_t>(i)].as_array();
    if (r.size() != 6) throw std::invalid_argument("a balance matrix is 6 × 6");
    for (int j = 0; j < 6; ++j) m(i, j) = r[static_cast<std::size_t>(j)].to_number<double>();
  }
  return m;
}

std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

std::vector<SetPoint> matrix_points(const RunSpec& spec) {
  std::vector<SetPoint> out;
  out.reserve(spec.alpha_deg.size() * spec.beta_deg.size() * spec.omega_b_2v.size());
  for (double a : spec.alpha_deg) {
    for (double b : spec.beta_deg) {
      for (double w : spec.omega_b_2v) out.push_back({a, b, w});
    }
  }
  return out;
}

json::object to_json(const RunSpec& s) {
  json::object truth;
  switch (s.truth.kind) {
    case TruthSpec::Kind::gtm_t2:
    case TruthSpec::Kind::analytic:
      truth["model"] = s.truth.model;
      break;
    case TruthSpec::Kind::dataset:
      truth["dataset_id"] = s.truth.dataset_id;
      break;
  }
  return {
      {"configuration_id", s.configuration_id},
      {"kind", s.kind == PointKind::tare ? "tare" : "wind_on"},
      {"controls", {{"de_deg", s.controls.de_deg}, {"da_deg", s.controls.da_deg}, {"dr_deg", s.controls.dr_deg}}},
      {"matrix",
       {{"alpha_deg", numbers(s.alpha_deg)}, {"beta_deg", numbers(s.beta_deg)}, {"omega_b_2v", numbers(s.omega_b_2v)}}},
      {"revolutions", s.revolutions},
      {"sample_rate_hz", s.sample_rate_hz},
      {"tunnel", {{"velocity_m_s", s.velocity_m_s}}},
      {"source", s.external ? "external" : "simulated"},
      {"rig", s.rig},
      {"seed", s.seed},
      {"truth", std::move(truth)},
      {"pace", s.fast ? "fast" : "realtime"},
      {"closing_zero", s.closing_zero}};
}

RunSpec run_spec_from_json(const json::value& v) {
  const auto& o = v.as_object();
  RunSpec s;
  s.configuration_id = o.at("configuration_id").to_number<std::int64_t>();
  s.kind = o.at("kind").as_string() == "tare" ? PointKind::tare : PointKind::wind_on;
  const auto& c = o.at("controls").as_object();
  s.controls = {c.at("de_deg").to_number<double>(), c.at("da_deg").to_number<double>(),
                c.at("dr_deg").to_number<double>()};
  const auto& m = o.at("matrix").as_object();
  s.alpha_deg = numbers(m.at("alpha_deg"));
  s.beta_deg = numbers(m.at("beta_deg"));
  s.omega_b_2v = numbers(m.at("omega_b_2v"));
  s.revolutions = o.at("revolutions").to_number<std::uint32_t>();
  s.sample_rate_hz = o.at("sample_rate_hz").to_number<double>();
  s.velocity_m_s = o.at("tunnel").at("velocity_m_s").to_number<double>();
  s.external = o.at("source").as_string() == "external";
  s.rig = std::string(o.at("rig").as_string());
  s.seed = o.at("seed").to_number<std::uint64_t>();
  const auto& t = o.at("truth").as_object();
  if (const auto* d = t.if_contains("dataset_id")) {
    s.truth.kind = TruthSpec::Kind::dataset;
    s.truth.dataset_id = d->to_number<std::int64_t>();
  } else {
    s.truth.model = std::string(t.at("model").as_string());
    s.truth.kind = s.truth.model == "gtm-t2" ? TruthSpec::Kind::gtm_t2 : TruthSpec::Kind::analytic;
  }
  s.fast = o.at("pace").as_string() == "fast";
  const auto* closing = o.if_contains("closing_zero");
  s.closing_zero = closing != nullptr && closing->is_bool() && closing->as_bool();
  return s;
}

RigCharacteristics rig_for(const RunSpec& spec) {
  RigCharacteristics r;
  r.seed = mix(spec.seed ^ 0x5249475349ULL);
  return r;
}

RunPlan plan_for(std::int64_t run_id, const RunSpec& spec, const ModelGeometry& model, analysis::AeroModelPtr truth) {
  RunPlan p;
  p.run_id = static_cast<std::uint64_t>(run_id);
  p.kind = spec.kind;
  p.controls = spec.controls;
  p.points = matrix_points(spec);
  p.revolutions = spec.revolutions;
  p.sample_rate_hz = spec.sample_rate_hz;
  p.velocity_m_s = spec.velocity_m_s;
  p.model = model;
  p.truth = std::move(truth);
  p.seed = mix(spec.seed);
  p.closing_zero = spec.closing_zero;
  return p;
}

json::object to_json(const ModelGeometry& g) {
  return {{"span_m", g.span_m},
          {"area_m2", g.area_m2},
          {"chord_m", g.chord_m},
          {"mrc_x_frac_chord", g.mrc_x_frac_chord},
          {"balance_centre_m", vec3(g.balance_centre_m)},
          {"mass_kg", g.mass_kg},
          {"cg_m", vec3(g.cg_m)},
          {"inertia_kg_m2",
           {{"ixx", g.inertia_kg_m2(0, 0)},
            {"iyy", g.inertia_kg_m2(1, 1)},
            {"izz", g.inertia_kg_m2(2, 2)},
            {"ixz", -g.inertia_kg_m2(0, 2)}}}};
}

ModelGeometry model_geometry_from_json(const json::value& v) {
  const auto& o = v.as_object();
  ModelGeometry g;
  g.span_m = o.at("span_m").to_number<double>();
  g.area_m2 = o.at("area_m2").to_number<double>();
  g.chord_m = o.at("chord_m").to_number<double>();
  g.mrc_x_frac_chord = o.at("mrc_x_frac_chord").to_number<double>();
  g.balance_centre_m = vec3(o.at("balance_centre_m"));
  g.mass_kg = o.at("mass_kg").to_number<double>();
  g.cg_m = vec3(o.at("cg_m"));
  const auto& i = o.at("inertia_kg_m2").as_object();
  g.inertia_kg_m2 = Eigen::Matrix3d::Zero();
  g.inertia_kg_m2(0, 0) = i.at("ixx").to_number<double>();
  g.inertia_kg_m2(1, 1) = i.at("iyy").to_number<double>();
  g.inertia_kg_m2(2, 2) = i.at("izz").to_number<double>();
  // The product of inertia Ixz enters the tensor with a minus sign.
  g.inertia_kg_m2(0, 2) = g.inertia_kg_m2(2, 0) = -i.at("ixz").to_number<double>();
  return g;
}

analysis::AeroModelPtr gtm_t2_truth() {
  static std::once_flag once;
  static analysis::AeroModelPtr model;
  std::call_once(once, [] {
    model = analysis::make_gtm_t2_model({data::gtm_t2_file("static.csv"), data::gtm_t2_file("rotary_increment.csv"),
                                         data::gtm_t2_file("elevator_increment.csv"),
                                         data::gtm_t2_file("rudder_increment.csv"),
                                         data::gtm_t2_file("right_aileron_increment.csv")});
  });
  return model;
}

analysis::AeroModelPtr analytic_truth(const std::vector<std::string>& components) {
  return std::make_shared<analysis::AnalyticAircraft>(components);
}

analysis::AeroModelPtr grid_truth(const std::vector<analysis::TestPoint>& points) {
  std::set<double> a;
  std::set<double> b;
  std::set<double> w;
  for (const auto& p : points) {
    a.insert(p.alpha_deg);
    b.insert(p.beta_deg);
    w.insert(p.omega_b_2v);
  }
  std::vector<std::vector<double>> axes{{a.begin(), a.end()}, {b.begin(), b.end()}, {w.begin(), w.end()}};
  const std::size_t samples = a.size() * b.size() * w.size();
  std::vector<double> values(samples * 6, 0.0);
  std::vector<int> hits(samples, 0);
  for (const auto& p : points) {
    const auto ia = static_cast<std::size_t>(std::distance(a.begin(), a.find(p.alpha_deg)));
    const auto ib = static_cast<std::size_t>(std::distance(b.begin(), b.find(p.beta_deg)));
    const auto iw = static_cast<std::size_t>(std::distance(w.begin(), w.find(p.omega_b_2v)));
    const std::size_t k = (ia * b.size() + ib) * w.size() + iw;
    const auto c = p.coefficients.as_array();
    // Repeated points are averaged.
    for (std::size_t j = 0; j < 6; ++j) values[k * 6 + j] += c[j];
    ++hits[k];
  }
  for (std::size_t k = 0; k < samples; ++k) {
    if (hits[k] == 0) {
      throw std::invalid_argument("the dataset's points do not fill their α × β × Ω̄ grid (" +
                                  std::to_string(std::count(hits.begin(), hits.end(), 0)) + " of " +
                                  std::to_string(samples) + " combinations missing)");
    }
    for (std::size_t j = 0; j < 6; ++j) values[k * 6 + j] /= hits[k];
  }
  analysis::BuildupTerm term;
  term.name = "dataset";
  term.table = analysis::GridTable(std::move(axes), 6, std::move(values));
  term.axes = {analysis::FlowVariable::alpha_deg, analysis::FlowVariable::beta_deg, analysis::FlowVariable::omega_b_2v};
  term.outputs = {analysis::Coefficient::cx, analysis::Coefficient::cy, analysis::Coefficient::cz,
                  analysis::Coefficient::cl, analysis::Coefficient::cm, analysis::Coefficient::cn};
  return std::make_shared<analysis::BuildupModel>(std::vector<analysis::BuildupTerm>{std::move(term)});
}

analysis::AeroModelPtr truth_for(const RunSpec& spec, const std::vector<std::string>& components,
                                 const std::function<std::vector<analysis::TestPoint>()>& dataset_points) {
  if (spec.kind != PointKind::wind_on) return nullptr;
  switch (spec.truth.kind) {
    case TruthSpec::Kind::gtm_t2:
      return gtm_t2_truth();
    case TruthSpec::Kind::analytic:
      return analytic_truth(components.empty() ? std::vector<std::string>{"B", "W", "H", "V"} : components);
    case TruthSpec::Kind::dataset:
      return grid_truth(dataset_points());
  }
  return nullptr;
}

json::object to_json(const BalanceCalibration& c) {
  return {{"interactions", matrix(c.interactions)}, {"second_order", matrix(c.second_order)}};
}

BalanceCalibration calibration_from_json(const json::value& v) {
  BalanceCalibration c;
  c.interactions = matrix(v.at("interactions"));
  c.second_order = matrix(v.at("second_order"));
  return c;
}

}  // namespace rotary::acquisition

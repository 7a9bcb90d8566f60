#include "server/runs/prediction_json.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rotary::runs {
namespace {

// The curves are drawn, not computed from (the modes carry the full precision):
// six significant digits are at most 5e-6 relative, far below a balance's
// resolution, and make the ~85 kB of a GTM prediction's curves ~50 kB, which is
// most of what the dashboard parses per prediction event. Stored predictions keep
// the curves so too.
double drawn_value(double v) {
  if (!std::isfinite(v) || v == 0.0) return v;
  std::array<char, 32> buf{};
  const auto end = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::general, 6).ptr;
  double out = v;
  std::from_chars(buf.data(), end, out);
  return out;
}

boost::json::array numbers(const std::vector<double>& v) {
  boost::json::array a;
  a.reserve(v.size());
  for (double d : v) a.emplace_back(drawn_value(d));
  return a;
}

boost::json::object curves_json(const analysis::SpinCurves& c) {
  boost::json::array fig2, fig3, fig4, eq;
  for (const auto& f : c.fig2) {
    fig2.push_back({{"alpha_deg", f.alpha_deg},
                    {"beta_deg", f.beta_deg},
                    {"omega_b_2v", numbers(f.omega_b_2v)},
                    {"cm_aero", numbers(f.cm_aero)},
                    {"cm_inertial", numbers(f.cm_inertial)}});
  }
  for (const auto& f : c.fig3) {
    fig3.push_back(
        {{"beta_deg", f.beta_deg}, {"alpha_deg", numbers(f.alpha_deg)}, {"omega_b_2v", numbers(f.omega_b_2v)}});
  }
  for (const auto& f : c.fig4) {
    fig4.push_back({{"alpha_deg", f.alpha_deg},
                    {"beta_deg", numbers(f.beta_deg)},
                    {"cl_aero", numbers(f.cl_aero)},
                    {"cl_inertial", numbers(f.cl_inertial)}});
  }
  for (const auto& e : c.equilibria) {
    eq.push_back({{"alpha_deg", drawn_value(e.alpha_deg)},
                  {"beta_deg", drawn_value(e.beta_deg)},
                  {"omega_b_2v", drawn_value(e.omega_b_2v)},
                  {"cn_aero", drawn_value(e.cn_aero)},
                  {"cn_inertial", drawn_value(e.cn_inertial)}});
  }
  // Figs. 5, 6 and 7 are the equilibria read along α: β_eq, Ω̄_eq, and Cn both ways.
  return {
      {"fig2", std::move(fig2)}, {"fig3", std::move(fig3)}, {"fig4", std::move(fig4)}, {"equilibria", std::move(eq)}};
}

}  // namespace

boost::json::object to_json(const analysis::SpinMode& m) {
  boost::json::array bracket;
  for (const auto& b : m.bracket) {
    bracket.push_back({{"alpha_deg", b.alpha_deg}, {"beta_deg", b.beta_deg}, {"omega_b_2v", b.omega_b_2v}});
  }
  return {{"direction", analysis::direction_name(m.direction)},
          {"alpha_deg", m.alpha_deg},
          {"beta_deg", m.beta_deg},
          {"omega_b_2v", m.omega_b_2v},
          {"stable", m.stable},
          {"slope_per_deg", m.slope_per_deg},
          {"CL", m.c_lift},
          {"CD", m.c_drag},
          {"velocity_m_s", m.velocity_m_s},
          {"rate_rad_s", m.rate_rad_s},
          {"rate_rpm", m.rate_rpm},
          {"radius_m", m.radius_m},
          {"sigma_deg", m.sigma_deg},
          {"turn_period_s", m.turn_period_s},
          {"descent_rate_m_s", m.descent_rate_m_s},
          {"height_loss_per_turn_m", m.height_loss_per_turn_m},
          {"bracketing_points", std::move(bracket)}};
}

boost::json::object to_json(const analysis::SpinPrediction& p) {
  boost::json::array modes;
  for (const auto& m : p.modes) modes.push_back(to_json(m));
  boost::json::array notes;
  for (const auto& n : p.notes) notes.emplace_back(n);
  return {{"modes", std::move(modes)},
          {"curves", {{"right", curves_json(p.right)}, {"left", curves_json(p.left)}}},
          {"points_used", p.points_used},
          {"density_kg_m3", p.density_kg_m3},
          {"notes", std::move(notes)}};
}

namespace {

// Reading back what to_json wrote: a missing or mistyped member is a damaged record.
const boost::json::value& member(const boost::json::object& o, std::string_view key) {
  const auto* v = o.if_contains(key);
  if (v == nullptr) throw std::invalid_argument("a stored prediction lacks '" + std::string(key) + "'");
  return *v;
}

double number(const boost::json::object& o, std::string_view key) {
  const auto& v = member(o, key);
  if (!v.is_number()) throw std::invalid_argument("a stored prediction's '" + std::string(key) + "' is no number");
  return v.to_number<double>();
}

const boost::json::object& object_of(const boost::json::value& v, std::string_view what) {
  if (!v.is_object()) throw std::invalid_argument("a stored prediction's " + std::string(what) + " is no object");
  return v.get_object();
}

const boost::json::array& array(const boost::json::object& o, std::string_view key) {
  const auto& v = member(o, key);
  if (!v.is_array()) throw std::invalid_argument("a stored prediction's '" + std::string(key) + "' is no array");
  return v.get_array();
}

std::vector<double> numbers_of(const boost::json::object& o, std::string_view key) {
  std::vector<double> out;
  for (const auto& v : array(o, key)) {
    if (!v.is_number())
      throw std::invalid_argument("a stored prediction's '" + std::string(key) + "' has a non-number");
    out.push_back(v.to_number<double>());
  }
  return out;
}

analysis::SpinCurves curves_from_json(const boost::json::object& c) {
  analysis::SpinCurves out;
  for (const auto& v : array(c, "fig2")) {
    const auto& f = object_of(v, "fig2");
    out.fig2.push_back({number(f, "alpha_deg"), number(f, "beta_deg"), numbers_of(f, "omega_b_2v"),
                        numbers_of(f, "cm_aero"), numbers_of(f, "cm_inertial")});
  }
  for (const auto& v : array(c, "fig3")) {
    const auto& f = object_of(v, "fig3");
    out.fig3.push_back({number(f, "beta_deg"), numbers_of(f, "alpha_deg"), numbers_of(f, "omega_b_2v")});
  }
  for (const auto& v : array(c, "fig4")) {
    const auto& f = object_of(v, "fig4");
    out.fig4.push_back(
        {number(f, "alpha_deg"), numbers_of(f, "beta_deg"), numbers_of(f, "cl_aero"), numbers_of(f, "cl_inertial")});
  }
  for (const auto& v : array(c, "equilibria")) {
    const auto& e = object_of(v, "equilibrium");
    out.equilibria.push_back({number(e, "alpha_deg"), number(e, "beta_deg"), number(e, "omega_b_2v"),
                              number(e, "cn_aero"), number(e, "cn_inertial")});
  }
  return out;
}

}  // namespace

analysis::SpinMode mode_from_json(const boost::json::value& v) {
  const auto& o = object_of(v, "mode");
  analysis::SpinMode m;
  const auto& direction = member(o, "direction");
  if (direction == "right") {
    m.direction = analysis::SpinDirection::right;
  } else if (direction == "left") {
    m.direction = analysis::SpinDirection::left;
  } else {
    throw std::invalid_argument("a stored prediction's mode has no direction right or left");
  }
  const auto& stable = member(o, "stable");
  if (!stable.is_bool()) throw std::invalid_argument("a stored prediction's mode has no stable flag");
  m.stable = stable.get_bool();
  m.alpha_deg = number(o, "alpha_deg");
  m.beta_deg = number(o, "beta_deg");
  m.omega_b_2v = number(o, "omega_b_2v");
  m.slope_per_deg = number(o, "slope_per_deg");
  m.c_lift = number(o, "CL");
  m.c_drag = number(o, "CD");
  m.velocity_m_s = number(o, "velocity_m_s");
  m.rate_rad_s = number(o, "rate_rad_s");
  m.rate_rpm = number(o, "rate_rpm");
  m.radius_m = number(o, "radius_m");
  m.sigma_deg = number(o, "sigma_deg");
  m.turn_period_s = number(o, "turn_period_s");
  m.descent_rate_m_s = number(o, "descent_rate_m_s");
  m.height_loss_per_turn_m = number(o, "height_loss_per_turn_m");
  for (const auto& b : array(o, "bracketing_points")) {
    const auto& p = object_of(b, "bracketing point");
    m.bracket.push_back({number(p, "alpha_deg"), number(p, "beta_deg"), number(p, "omega_b_2v")});
  }
  return m;
}

analysis::SpinPrediction prediction_from_json(const boost::json::value& v) {
  const auto& o = object_of(v, "prediction");
  analysis::SpinPrediction p;
  for (const auto& m : array(o, "modes")) p.modes.push_back(mode_from_json(m));
  const auto& curves = object_of(member(o, "curves"), "curves");
  p.right = curves_from_json(object_of(member(curves, "right"), "right curves"));
  p.left = curves_from_json(object_of(member(curves, "left"), "left curves"));
  const auto& used = member(o, "points_used");
  if (!used.is_int64() && !used.is_uint64())
    throw std::invalid_argument("a stored prediction's points_used is no count");
  p.points_used = static_cast<std::size_t>(used.to_number<std::uint64_t>());
  p.density_kg_m3 = number(o, "density_kg_m3");
  for (const auto& n : array(o, "notes")) {
    if (!n.is_string()) throw std::invalid_argument("a stored prediction's note is no text");
    p.notes.emplace_back(n.get_string());
  }
  return p;
}

}  // namespace rotary::runs

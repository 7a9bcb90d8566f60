#include "server/runs/prediction_json.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace rotary::runs {
namespace {

namespace json = boost::json;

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

json::array numbers(const std::vector<double>& v) {
  json::array a;
  a.reserve(v.size());
  for (double d : v) a.emplace_back(drawn_value(d));
  return a;
}

json::object curves_json(const analysis::SpinCurves& c) {
  json::array fig2, fig3, fig4, eq;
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

json::object to_json(const analysis::SpinMode& m) {
  json::array bracket;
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

json::object to_json(const analysis::SpinPrediction& p) {
  json::array modes;
  for (const auto& m : p.modes) modes.push_back(to_json(m));
  json::array notes;
  for (const auto& n : p.notes) notes.emplace_back(n);
  return {{"modes", std::move(modes)},
          {"curves", {{"right", curves_json(p.right)}, {"left", curves_json(p.left)}}},
          {"points_used", p.points_used},
          {"density_kg_m3", p.density_kg_m3},
          {"notes", std::move(notes)}};
}

}  // namespace rotary::runs

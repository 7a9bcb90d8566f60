#include "server/simulations/metrics_json.hpp"

#include "server/json/json_text.hpp"

namespace rotary::simulations {
namespace {

boost::json::object to_json(const analysis::Oscillation& o) {
  return {{"mean", o.mean},
          {"min", o.min},
          {"max", o.max},
          {"amplitude", o.amplitude},
          {"period_s", json::or_null(o.period_s)}};
}

boost::json::object to_json(const analysis::PhaseMetrics& p) {
  return {{"name", p.name},
          {"start_s", p.start_s},
          {"end_s", p.end_s},
          {"turns", p.turns},
          {"seconds_per_turn", json::or_null(p.seconds_per_turn)},
          {"height_loss_m", p.height_loss_m},
          {"height_loss_per_turn_m", json::or_null(p.height_loss_per_turn_m)},
          {"turn_rate_deg_s", p.mean_turn_rate_deg_s},
          {"alpha_deg", to_json(p.alpha_deg)},
          {"beta_deg", to_json(p.beta_deg)},
          {"theta_deg", to_json(p.theta_deg)},
          {"phi_deg", to_json(p.phi_deg)},
          {"velocity_m_s", to_json(p.velocity_m_s)}};
}

}  // namespace

boost::json::object to_json(const analysis::SpinMetrics& m) {
  boost::json::array phases;
  for (const auto& p : m.phases) phases.push_back(to_json(p));
  return {{"kind", analysis::spin_kind_name(m.kind)},
          {"phases", std::move(phases)},
          {"recovered_at_s", json::or_null(m.recovered_at_s)},
          {"turns_to_recover", json::or_null(m.turns_to_recover)},
          {"height_to_recover_m", json::or_null(m.height_to_recover_m)},
          {"seconds_to_recover", json::or_null(m.seconds_to_recover)}};
}

}  // namespace rotary::simulations

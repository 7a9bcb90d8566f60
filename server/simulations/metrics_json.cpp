#include "server/simulations/metrics_json.hpp"

#include <boost/json/array.hpp>

#include <cmath>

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
          {"outside_s", p.outside_s},
          {"beyond_data", p.beyond_data},
          {"alpha_deg", to_json(p.alpha_deg)},
          {"beta_deg", to_json(p.beta_deg)},
          {"theta_deg", to_json(p.theta_deg)},
          {"phi_deg", to_json(p.phi_deg)},
          {"velocity_m_s", to_json(p.velocity_m_s)}};
}

boost::json::value finite_or_null(double v) {
  return std::isfinite(v) ? boost::json::value(v) : boost::json::value(nullptr);
}

boost::json::object to_json(const analysis::EnvelopeExcursion& x) {
  return {{"table", x.table},
          {"variable", x.variable},
          {"range", boost::json::array{x.lo, x.hi}},
          {"first_exit_s", x.first_exit_s},
          {"outside_s", x.outside_s},
          {"worst", finite_or_null(x.worst)}};
}

boost::json::object to_json(const analysis::EnvelopeSummary& e) {
  boost::json::array tables;
  for (const auto& t : e.tables) tables.emplace_back(t);
  boost::json::array excursions;
  for (const auto& x : e.excursions) excursions.push_back(to_json(x));
  return {{"tables", std::move(tables)},
          {"outside_s", e.outside_s},
          {"first_exit_s", json::or_null(e.first_exit_s)},
          {"excursions", std::move(excursions)}};
}

}  // namespace

void add_integration(boost::json::object& metrics, const analysis::TimeHistory& h) {
  metrics["steps"] = h.steps;
  metrics["diverged_at_s"] = json::or_null(h.diverged_at_s);
  metrics["stopped"] = analysis::stop_reason_name(h.stopped);
  if (h.stopped_outside) {
    metrics["stopped_outside"] = {{"table", h.stopped_outside->table},
                                  {"variable", h.stopped_outside->variable},
                                  {"value", finite_or_null(h.stopped_outside->worst)}};
  } else {
    metrics["stopped_outside"] = nullptr;
  }
  metrics["envelope"] = to_json(h.envelope);
}

void add_trainer_flight(boost::json::object& metrics, const analysis::TrainerFlight& f, long long trainer_id,
                        std::uint64_t seed, std::optional<std::string_view> stopped) {
  boost::json::array events;
  bool uncovered = false;
  for (const auto& e : f.events) {
    events.push_back({{"t_s", e.t_s}, {"kind", e.kind}, {"detail", e.detail}});
    uncovered = uncovered || e.kind == "uncovered_controls";
  }
  metrics["trainer"] = {
      {"trainer_id", trainer_id},
      {"seed", seed},
      {"mode", f.mode ? boost::json::value(analysis::spin_mode_kind_name(*f.mode)) : boost::json::value(nullptr)},
      {"side", f.ksign > 0.0   ? "right"
               : f.ksign < 0.0 ? "left"
                               : "none"},
      {"departure_at_s", json::or_null(f.departure_at_s)},
      {"recovery_at_s", json::or_null(f.recovery_at_s)},
      {"frames", f.frames},
      {"uncovered_controls", uncovered},
      {"events", std::move(events)}};
  const bool ground = !f.rows.empty() && f.rows.back().row.altitude_m <= 0.0;
  metrics["steps"] = f.frames;
  metrics["diverged_at_s"] = nullptr;
  metrics["stopped"] = stopped ? *stopped : ground ? "ground" : "duration";
  metrics["stopped_outside"] = nullptr;
  metrics["envelope"] = {{"tables", boost::json::array()},
                         {"outside_s", 0.0},
                         {"first_exit_s", nullptr},
                         {"excursions", boost::json::array()}};
}

std::optional<double> trainer_recovery_at(const boost::json::value& metrics) {
  const auto* o = metrics.if_object();
  const auto* t = o != nullptr ? o->if_contains("trainer") : nullptr;
  const auto* r = t != nullptr && t->is_object() ? t->as_object().if_contains("recovery_at_s") : nullptr;
  if (r == nullptr || !r->is_number()) return std::nullopt;
  return r->to_number<double>();
}

std::vector<std::string> envelope_tables(const boost::json::value& metrics) {
  std::vector<std::string> out;
  const auto* o = metrics.if_object();
  const auto* e = o != nullptr ? o->if_contains("envelope") : nullptr;
  const auto* t = e != nullptr && e->is_object() ? e->as_object().if_contains("tables") : nullptr;
  if (t == nullptr || !t->is_array()) return out;
  for (const auto& name : t->as_array()) out.emplace_back(name.is_string() ? name.as_string().c_str() : "?");
  return out;
}

boost::json::object to_json(const analysis::SpinMetrics& m) {
  boost::json::array phases;
  for (const auto& p : m.phases) phases.push_back(to_json(p));
  return {{"kind", analysis::spin_kind_name(m.kind)},
          {"phases", std::move(phases)},
          {"recovered_at_s", json::or_null(m.recovered_at_s)},
          {"turns_to_recover", json::or_null(m.turns_to_recover)},
          {"height_to_recover_m", json::or_null(m.height_to_recover_m)},
          {"seconds_to_recover", json::or_null(m.seconds_to_recover)},
          {"outside_s", m.outside_s}};
}

}  // namespace rotary::simulations

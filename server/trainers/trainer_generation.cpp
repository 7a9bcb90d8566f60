#include "server/trainers/trainer_generation.hpp"

#include <boost/json/array.hpp>

#include <cmath>

#include "analysis/trainer/trainer_acceptance.hpp"
#include "analysis/trainer/trainer_fit.hpp"
#include "server/simulations/simulation_service.hpp"
#include "server/trainers/trainer_card_json.hpp"
#include "server/trainers/trainer_flight_request.hpp"

namespace rotary::trainers {
namespace {

// The tolerances for a trainer that reproduces its 6-DOF flights.
constexpr double seconds_per_turn_fraction = 0.10;
constexpr double alpha_mean_deg = 3.0;
constexpr double theta_mean_deg = 5.0;
constexpr double turns_to_recover = 0.5;

analysis::TrainerFlightSpec spec_of(const GenerationPlan& plan, const PlannedFlight& f,
                                    const analysis::ControlGearing& g) {
  analysis::TrainerFlightSpec s;
  s.start.ias_kt = analysis::ias_kt_of_tas(plan.velocity_m_s, plan.altitude_m);
  s.start.altitude_ft = plan.altitude_m / analysis::m_per_ft;
  s.steps = script_of_knots(f.knots, "controls", g, f.recovery_at_s);
  s.duration_s = f.request.at("duration_s").to_number<double>();
  s.stop_after_recovery_s = std::nullopt;
  return s;
}

// How long after the recovery input the knots' controls first read as the flight's
// combination (the senses of trainer_model.cpp: beyond a third of travel).
double lead_s(const PlannedFlight& f, const analysis::ControlGearing& g, double direction) {
  if (!f.recovery_at_s) return 0.0;
  const auto steps = script_of_knots(f.knots, "controls", g, f.recovery_at_s);
  std::vector<analysis::ControlKnot> knots;
  for (const auto& s : steps) {
    const double t = s.value + s.ramp_s;
    knots.push_back({t, {*s.stick_longitudinal, *s.stick_lateral, *s.rudder}});
  }
  const analysis::ControlSchedule schedule(std::move(knots));
  analysis::ModeParameters probe;
  probe.recovery.push_back({"", "", f.combination.rudder, f.combination.lateral, f.combination.longitudinal,
                            analysis::RecoveryEffect::recovers, analysis::Range{1, 1}, std::nullopt});
  for (double t = *f.recovery_at_s; t < *f.recovery_at_s + 5.0; t += 0.005) {
    const auto c = schedule.at(t);  // as (stick_longitudinal, stick_lateral, rudder)
    const analysis::PilotControls pc{c.de_deg, c.da_deg, c.dr_deg, 0.0};
    if (analysis::recovery_rule(probe, pc, direction) != nullptr) return t - *f.recovery_at_s;
  }
  return 0.0;
}

analysis::TrainerFitInputs fit_inputs(const GenerationPlan& plan, const std::vector<FlownFlight>& flown) {
  analysis::TrainerFitInputs in;
  in.name = plan.name;
  in.reference = plan.reference;
  in.mass_case = plan.mass_case;
  in.gearing = plan.gearing;
  for (const auto& f : flown) {
    const auto& metrics = f.metrics;
    const auto trace = simulations::spin_trace_of(f.rows);
    const std::string source = "simulation " + std::to_string(f.simulation_id);
    if (f.plan->role == "spin") {
      in.spin = metrics;
      in.spin_trace = trace;
      in.spin_source = source;
      for (std::size_t i = 0; i < trace.t_s.size(); ++i) {
        if (trace.t_s[i] >= plan.rudder_at_s) {
          in.departure_alpha_deg = trace.alpha_deg[i];
          break;
        }
      }
      continue;
    }
    analysis::RecoveryFlight r = f.plan->combination;
    r.source = source;
    r.lead_s = lead_s(*f.plan, plan.gearing, plan.direction);
    r.metrics = metrics;
    r.trace = trace;
    in.recoveries.push_back(std::move(r));
  }
  for (const auto& n : plan.not_covered) in.recoveries.push_back(n);
  return in;
}

boost::json::value number_or_null(const std::optional<double>& v) { return v ? boost::json::value(*v) : nullptr; }

// One comparison of the trainer's figure with the 6-DOF's.
boost::json::object residual(const std::string& flight, const std::string& quantity, std::optional<double> sixdof,
                             std::optional<double> trainer, double tolerance, bool relative, bool& all_within) {
  std::optional<double> diff;
  if (sixdof && trainer) diff = relative ? (*trainer - *sixdof) / *sixdof : *trainer - *sixdof;
  const bool within = diff && std::abs(*diff) <= tolerance;
  all_within = all_within && within;
  return {{"flight", flight},
          {"quantity", quantity},
          {"sixdof", number_or_null(sixdof)},
          {"trainer", number_or_null(trainer)},
          {"residual", number_or_null(diff)},
          {"tolerance", tolerance},
          {"relative", relative},
          {"within", within}};
}

boost::json::object card_item(const std::string& id, const std::string& flight, const std::string& test_item,
                              const std::string& phase, boost::json::array checks) {
  return {{"id", id}, {"flight", flight}, {"test_item", test_item}, {"phase", phase}, {"checks", std::move(checks)}};
}

// The aircraft's own Table A2, from its 6-DOF: the developed spin's figures, and each
// combination's turns to recover (or that the spin goes on).
boost::json::object write_card(const GenerationPlan& plan, const std::vector<FlownFlight>& flown,
                               const std::map<std::string, analysis::TrainerFlightSpec>& specs) {
  boost::json::object flights;
  for (const auto& [role, spec] : specs) flights[role] = to_json(spec);
  boost::json::array items;
  for (const auto& f : flown) {
    const auto& m = f.metrics;
    const std::string sim = " (simulation " + std::to_string(f.simulation_id) + ")";
    if (f.plan->role == "spin") {
      const auto* d = m.phase("developed");
      const double spt = *d->seconds_per_turn;
      items.push_back(card_item("spin", "spin", "Developed spin, pro-spin controls held" + sim, "developed",
                                {{{"quantity", "seconds_per_turn"},
                                  {"min", spt * (1 - seconds_per_turn_fraction)},
                                  {"max", spt * (1 + seconds_per_turn_fraction)}},
                                 {{"quantity", "alpha_mean_deg"},
                                  {"min", d->alpha_deg.mean - alpha_mean_deg},
                                  {"max", d->alpha_deg.mean + alpha_mean_deg}},
                                 {{"quantity", "theta_mean_deg"},
                                  {"min", d->theta_deg.mean - theta_mean_deg},
                                  {"max", d->theta_deg.mean + theta_mean_deg}}}));
      continue;
    }
    if (analysis::left_data(m)) continue;  // named in not_checkable
    if (m.turns_to_recover) {
      const double n = *m.turns_to_recover;
      items.push_back(card_item(f.plan->role, f.plan->role, "Recovery: " + f.plan->role + sim, "spin",
                                {{{"quantity", "turns_to_recover"},
                                  {"min", std::max(0.0, n - turns_to_recover)},
                                  {"max", n + turns_to_recover}}}));
    } else {
      items.push_back(card_item(f.plan->role, f.plan->role,
                                "Recovery attempt: " + f.plan->role + sim + ": the spin goes on", "spin",
                                {{{"quantity", "recovered"}, {"equals", "no"}}}));
    }
  }
  boost::json::array not_checkable;
  for (const auto& f : flown) {
    if (f.plan->role == "spin" || !analysis::left_data(f.metrics)) continue;
    not_checkable.push_back({{"item", f.plan->role},
                             {"phrase", "recovery with " + f.plan->role},
                             {"why", "the 6-DOF's recovery (simulation " + std::to_string(f.simulation_id) +
                                         ") left the aerodynamic data: the trainer leaves it not covered"}});
  }
  for (const auto& n : plan.not_covered) {
    not_checkable.push_back(
        {{"item", n.name},
         {"phrase", "recovery with " + n.name},
         {"why", "the aircraft's data do not cover these controls: the trainer does not invent their turns"}});
  }
  return {{"name", plan.name + ": acceptance from its 6-DOF flights"},
          {"notes",
           "Written by Rotary from the 6-DOF's metrics of the flights the trainer was fitted to; tolerances "
           "as issue 16 asks: seconds per turn 10 %, mean alpha 3 deg, mean pitch 5 deg, turns to recover 0.5."},
          {"flights", std::move(flights)},
          {"items", std::move(items)},
          {"not_checkable", std::move(not_checkable)}};
}

}  // namespace

GeneratedTrainer build_generated_trainer(const GenerationPlan& plan, const std::vector<FlownFlight>& flown,
                                         const analysis::SixDofParameters& sixdof) {
  GeneratedTrainer out;
  out.document.parameters = analysis::fit_trainer(fit_inputs(plan, flown));
  out.document.aircraft_id = plan.aircraft_id;
  out.document.aero = plan.aero;
  boost::json::object sims;
  for (const auto& f : flown) sims[f.plan->role] = f.simulation_id;
  out.document.sources = {{"all", "fitted to the aircraft's 6-DOF flights (provenance.simulations)"}};
  analysis::SixDofNormalFlight normal(sixdof);
  analysis::TrainerContext ctx{&out.document.parameters, &normal, {}};
  std::map<std::string, analysis::TrainerFlightSpec> specs;
  boost::json::array residuals;
  bool within = true;
  for (const auto& f : flown) {
    const auto spec = spec_of(plan, *f.plan, out.document.parameters.gearing);
    specs[f.plan->role] = spec;
    const auto& six = f.metrics;
    const auto tr = analysis::trainer_metrics(analysis::fly_spec(ctx, spec, 1));
    if (f.plan->role == "spin") {
      const auto* a = six.phase("developed");
      const auto* b = tr.phase("developed");
      const auto get = [](const analysis::PhaseMetrics* p, auto fn) {
        return p ? std::optional<double>(fn(*p)) : std::nullopt;
      };
      residuals.push_back(residual("spin", "seconds_per_turn", a ? a->seconds_per_turn : std::nullopt,
                                   b ? b->seconds_per_turn : std::nullopt, seconds_per_turn_fraction, true, within));
      residuals.push_back(residual("spin", "alpha_mean_deg", get(a, [](auto& p) { return p.alpha_deg.mean; }),
                                   get(b, [](auto& p) { return p.alpha_deg.mean; }), alpha_mean_deg, false, within));
      residuals.push_back(residual("spin", "theta_mean_deg", get(a, [](auto& p) { return p.theta_deg.mean; }),
                                   get(b, [](auto& p) { return p.theta_deg.mean; }), theta_mean_deg, false, within));
    } else if (analysis::left_data(six)) {
      residuals.push_back({{"flight", f.plan->role},
                           {"quantity", "beyond_data"},
                           {"sixdof", "the recovery left the aerodynamic data"},
                           {"trainer", "not covered"},
                           {"within", true}});
    } else if (six.turns_to_recover) {
      residuals.push_back(residual(f.plan->role, "turns_to_recover", six.turns_to_recover, tr.turns_to_recover,
                                   turns_to_recover, false, within));
    } else {
      const bool same = !tr.turns_to_recover;
      within = within && same;
      residuals.push_back({{"flight", f.plan->role},
                           {"quantity", "recovered"},
                           {"sixdof", "no"},
                           {"trainer", tr.turns_to_recover ? "yes" : "no"},
                           {"within", same}});
    }
  }
  out.reproduces = within;
  out.card = write_card(plan, flown, specs);
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = 1; s <= 20; ++s) seeds.push_back(s);
  const auto acceptance = analysis::run_acceptance(ctx, read_trainer_card(out.card), seeds);
  boost::json::array not_covered;
  for (const auto& n : plan.not_covered) not_covered.emplace_back(n.name);
  out.provenance = {{"method", "fitted to the 6-DOF flights on the aircraft's aerodynamic data (docs/TRAINER.md)"},
                    {"simulations", std::move(sims)},
                    {"residuals", std::move(residuals)},
                    {"reproduces", out.reproduces},
                    {"not_covered", std::move(not_covered)},
                    {"acceptance", to_json(acceptance)}};
  return out;
}

}  // namespace rotary::trainers

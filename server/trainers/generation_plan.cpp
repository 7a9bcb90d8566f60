#include "server/trainers/generation_plan.hpp"

#include <boost/json/array.hpp>

#include <algorithm>
#include <cmath>

#include "server/json/analysis_json.hpp"
#include "server/json/field_reader.hpp"
#include "server/simulations/simulation_request.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/trainers/trainer_json.hpp"

namespace rotary::trainers {
namespace {

using analysis::ControlSense;
using analysis::StickSense;
using json::FieldError;
using json::FieldReader;

constexpr double spin_duration_s = 40.0;
constexpr double recovery_at_s = 25.0;
constexpr double recovery_duration_s = 50.0;

// A combination as surfaces (at full travel) and as senses relative to the spin.
struct Combination {
  const char* name;
  double de, da, dr;  // in units of full travel, right spin: +1 down / right-aileron-down / trailing edge left
  ControlSense rudder, lateral;
  StickSense longitudinal;
};

// The data's recovery controls (GTM's rb_recovery: stick forward, anti-spin rudder),
// each control alone, all neutral, and the aileron either way.
constexpr Combination combinations[] = {
    {"recovery controls", 1, 0, 1, ControlSense::against_spin, ControlSense::neutral, StickSense::forward},
    {"all neutral", 0, 0, 0, ControlSense::neutral, ControlSense::neutral, StickSense::neutral},
    {"rudder only", 0, 0, 1, ControlSense::against_spin, ControlSense::neutral, StickSense::neutral},
    {"elevator only", 1, 0, 0, ControlSense::neutral, ControlSense::neutral, StickSense::forward},
    {"aileron with the spin", 0, -1, 0, ControlSense::neutral, ControlSense::with_spin, StickSense::neutral},
    {"aileron against the spin", 0, 1, 0, ControlSense::neutral, ControlSense::against_spin, StickSense::neutral},
};

boost::json::object knot(double t, const analysis::ControlSetting& s) {
  return {{"t_s", t}, {"de_deg", s.de_deg}, {"da_deg", s.da_deg}, {"dr_deg", s.dr_deg}};
}

// The settings the data were taken at (a GTM database covers every setting within its tables).
std::vector<analysis::ControlSetting> tested_settings(store::Connection& c, const boost::json::value& aero,
                                                      store::Id aircraft_id) {
  std::vector<analysis::ControlSetting> out;
  const auto* o = aero.if_object();
  if (o == nullptr) return out;
  std::vector<store::Id> ids;
  if (const auto* d = o->if_contains("dataset_ids"); d != nullptr && d->is_array()) {
    for (const auto& v : d->as_array()) ids.push_back(v.to_number<store::Id>());
  }
  const auto* cfg = o->if_contains("configuration_id");
  for (const auto& d : store::list_datasets(c, aircraft_id)) {
    const bool listed = std::find(ids.begin(), ids.end(), d.id) != ids.end();
    const bool of_config = cfg != nullptr && cfg->is_number() && d.configuration_id == cfg->to_number<store::Id>();
    if (listed || of_config) out.push_back(d.controls);
  }
  return out;
}

bool covered(const std::vector<analysis::ControlSetting>& tested, bool gtm, const analysis::ControlSetting& s) {
  if (gtm) return true;
  if (tested.empty()) return false;
  const auto within = [&](double analysis::ControlSetting::*axis, double v) {
    const auto [lo, hi] = std::minmax_element(tested.begin(), tested.end(),
                                              [&](const auto& a, const auto& b) { return a.*axis < b.*axis; });
    return v >= (*lo).*axis - 1e-6 && v <= (*hi).*axis + 1e-6;
  };
  return within(&analysis::ControlSetting::de_deg, s.de_deg) && within(&analysis::ControlSetting::da_deg, s.da_deg) &&
         within(&analysis::ControlSetting::dr_deg, s.dr_deg);
}

analysis::MassCase mass_case_for(store::Connection& c, FieldReader& r, store::Id aircraft_id) {
  if (const auto* inline_mc = r.optional_value("mass_case"))
    return json::read_mass_case(FieldReader(*inline_mc, "mass_case"));
  const auto cases = store::list_mass_cases(c, aircraft_id);
  if (const auto id = r.optional_integer("mass_case_id")) {
    for (const auto& m : cases) {
      if (m.id == *id) return m.mass_case;
    }
    throw FieldError("mass_case_id",
                     "aircraft " + std::to_string(aircraft_id) + " has no mass case " + std::to_string(*id));
  }
  if (cases.size() == 1) return cases.front().mass_case;
  throw FieldError("mass_case_id", "aircraft " + std::to_string(aircraft_id) + " has " + std::to_string(cases.size()) +
                                       " mass cases: say which");
}

double travel(FieldReader& r, std::string_view key, double fallback) {
  const double v = r.optional_number(key).value_or(fallback);
  if (!(v > 0.0 && v <= 60.0)) throw FieldError(r.path_of(key), "must be from 0 to 60 deg");
  return v;
}

boost::json::object base_request(const GenerationPlan& p, double duration_s) {
  boost::json::object o{{"aircraft_id", p.aircraft_id},
                        {"mass_case", json::to_json(p.mass_case)},
                        {"initial", {{"kind", "trim"}, {"velocity_m_s", p.velocity_m_s}, {"altitude_m", p.altitude_m}}},
                        {"duration_s", duration_s},
                        {"output_interval_s", 0.05}};
  if (!p.aero.is_null()) o["aero"] = p.aero;
  return o;
}

// Glide trim, then the Appendix's entry with the data's pro-spin controls: stick full
// aft at 1 s, full pro-spin rudder at rudder_at_s (GTM's rb_prospin setting), held.
boost::json::array entry_knots(const GenerationPlan& p, double de_trim, double until_s) {
  const analysis::ControlSetting aft{-p.gearing.elevator_max_deg, 0.0, 0.0};
  const analysis::ControlSetting pro{-p.gearing.elevator_max_deg, 0.0, -p.direction * p.gearing.rudder_max_deg};
  return {knot(0.0, {de_trim, 0.0, 0.0}), knot(1.0, aft), knot(p.rudder_at_s - 0.5, aft), knot(p.rudder_at_s, pro),
          knot(until_s, pro)};
}

PlannedFlight planned(store::Connection& c, const GenerationPlan& p, std::string role, boost::json::array knots,
                      double duration_s, std::optional<double> recovery_at) {
  boost::json::object req = base_request(p, duration_s);
  req["controls"] = knots;
  if (recovery_at) req["recovery_at_s"] = *recovery_at;
  PlannedFlight f;
  f.prepared = simulations::prepare_simulation(c, req);  // the same checks as POST /api/v1/simulations
  f.role = std::move(role);
  f.knots = std::move(knots);
  f.request = std::move(req);
  f.recovery_at_s = recovery_at;
  return f;
}

}  // namespace

GenerationPlan plan_generation(store::Connection& c, store::Id aircraft_id, const boost::json::value& body) {
  FieldReader r(body, "");
  const auto aircraft = store::find_aircraft(c, aircraft_id);
  if (!aircraft) throw FieldError("aircraft_id", "aircraft " + std::to_string(aircraft_id) + " does not exist");
  GenerationPlan p;
  p.aircraft_id = aircraft_id;
  p.reference = aircraft->reference;
  p.mass_case = mass_case_for(c, r, aircraft_id);
  p.name = r.optional_string("name").value_or(aircraft->name + " trainer (generated from its data)");
  const std::string dir = r.optional_string("direction").value_or("right");
  if (dir != "right" && dir != "left") throw FieldError("direction", "must be right or left");
  p.direction = dir == "right" ? 1.0 : -1.0;
  p.altitude_m = r.optional_number("altitude_m").value_or(p.mass_case.altitude_m);
  p.velocity_m_s = r.optional_number("velocity_m_s").value_or(40.0);
  if (const auto* a = r.optional_value("aero")) p.aero = *a;
  // Full travel of each control: the data's control range (GTM's: ±20° elevator and aileron, ±30° rudder).
  p.gearing.elevator_max_deg = travel(r, "elevator_max_deg", 20.0);
  p.gearing.aileron_max_deg = travel(r, "aileron_max_deg", 20.0);
  p.gearing.rudder_max_deg = travel(r, "rudder_max_deg", 30.0);
  p.gearing.trim_min_deg = 0.0;
  p.gearing.trim_max_deg = 0.0;
  p.gearing.elevator_per_trim_deg = 0.0;
  r.finish();
  // The glide's elevator: a request without controls holds the trim.
  const auto trimmed = simulations::prepare_simulation(c, base_request(p, spin_duration_s));
  const double de_trim = trimmed.inputs.controls.at(0.0).de_deg;
  p.flights.push_back(planned(c, p, "spin", entry_knots(p, de_trim, spin_duration_s), spin_duration_s, std::nullopt));
  const auto tested = tested_settings(c, p.aero, aircraft_id);
  for (const auto& k : combinations) {
    const analysis::ControlSetting s{k.de * p.gearing.elevator_max_deg, k.da * p.direction * p.gearing.aileron_max_deg,
                                     k.dr * p.direction * p.gearing.rudder_max_deg};
    analysis::RecoveryFlight combo{k.name, k.rudder, k.lateral, k.longitudinal, true, "", {}, {}};
    if (!covered(tested, p.aero.is_null(), s)) {
      combo.covered = false;
      combo.source = "not covered: no dataset was taken at these controls";
      p.not_covered.push_back(combo);
      continue;
    }
    auto knots = entry_knots(p, de_trim, recovery_at_s);
    knots.push_back(knot(recovery_at_s + 0.5, s));
    PlannedFlight f = planned(c, p, k.name, std::move(knots), recovery_duration_s, recovery_at_s);
    f.combination = combo;
    p.flights.push_back(std::move(f));
  }
  return p;
}

}  // namespace rotary::trainers

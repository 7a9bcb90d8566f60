#include "server/trainers/trainer_card_json.hpp"

#include <boost/json/array.hpp>

#include "server/json/field_reader.hpp"
#include "server/simulations/card_json.hpp"

namespace rotary::trainers {
namespace {

using json::FieldError;
using json::FieldReader;

double fraction(FieldReader& r, std::string_view key) {
  const double v = r.number(key);
  if (!(v >= -1.0 && v <= 1.0)) throw FieldError(r.path_of(key), "must be a fraction of full travel, -1 to 1");
  return v;
}

std::optional<double> optional_fraction(FieldReader& r, std::string_view key) {
  if (!r.has(key)) return std::nullopt;
  return fraction(r, key);
}

void read_trigger(FieldReader t, analysis::ScriptStep& s) {
  using analysis::TriggerKind;
  int given = 0;
  if (const auto v = t.optional_number("t_s")) s.trigger = TriggerKind::time, s.value = *v, ++given;
  if (const auto v = t.optional_number("after_s")) s.trigger = TriggerKind::after, s.value = *v, ++given;
  if (const auto v = t.optional_number("aoa_units")) s.trigger = TriggerKind::aoa_units, s.value = *v, ++given;
  if (const auto v = t.optional_number("turns")) s.trigger = TriggerKind::turns, s.value = *v, ++given;
  if (const auto v = t.optional_string("phase")) {
    s.trigger = TriggerKind::phase;
    ++given;
    bool known = false;
    for (auto p : {analysis::TrainerPhase::normal, analysis::TrainerPhase::gyration, analysis::TrainerPhase::entry,
                   analysis::TrainerPhase::developed, analysis::TrainerPhase::recovery}) {
      if (analysis::trainer_phase_name(p) == *v) s.phase = p, known = true;
    }
    if (!known) throw FieldError(t.path_of("phase"), "must be normal, gyration, entry, developed or recovery");
  }
  if (const auto* v = t.optional_value("stopped")) {
    if (!v->is_bool() || !v->as_bool()) throw FieldError(t.path_of("stopped"), "must be true");
    s.trigger = TriggerKind::stopped;
    ++given;
  }
  if (given != 1) throw FieldError(t.path(), "give one of t_s, after_s, aoa_units, turns, phase, stopped");
  if (s.value < 0.0) throw FieldError(t.path(), "must not be negative");
  t.finish();
}

analysis::ScriptStep read_step(FieldReader r) {
  analysis::ScriptStep s;
  read_trigger(r.object("at"), s);
  s.delay_s = r.optional_number("delay_s").value_or(0.0);
  s.ramp_s = r.optional_number("ramp_s").value_or(0.0);
  if (s.delay_s < 0.0) throw FieldError(r.path_of("delay_s"), "must not be negative");
  if (s.ramp_s < 0.0) throw FieldError(r.path_of("ramp_s"), "must not be negative");
  s.stick_longitudinal = optional_fraction(r, "stick_longitudinal");
  s.stick_lateral = optional_fraction(r, "stick_lateral");
  s.rudder = optional_fraction(r, "rudder");
  s.trim_deg = r.optional_number("trim_deg");
  if (s.trim_deg && (*s.trim_deg < -20.0 || *s.trim_deg > 20.0))
    throw FieldError(r.path_of("trim_deg"), "must be within ±20");
  if (const auto t = r.optional_string("technique")) {
    bool known = false;
    for (auto m : {analysis::LongitudinalMode::manual, analysis::LongitudinalMode::hold_level,
                   analysis::LongitudinalMode::pull_out}) {
      if (analysis::longitudinal_mode_name(m) == *t) s.longitudinal = m, known = true;
    }
    if (!known) throw FieldError(r.path_of("technique"), "must be manual, hold_level or pull_out");
    if (s.stick_longitudinal && s.longitudinal != analysis::LongitudinalMode::manual) {
      throw FieldError(r.path_of("technique"), "a technique flies the longitudinal stick: give no stick_longitudinal");
    }
  }
  s.pull_out_g = r.optional_number("pull_out_g").value_or(2.5);
  if (!(s.pull_out_g >= 1.0 && s.pull_out_g <= 7.0)) throw FieldError(r.path_of("pull_out_g"), "must be from 1 to 7 g");
  if (const auto* v = r.optional_value("recovery")) {
    if (!v->is_bool()) throw FieldError(r.path_of("recovery"), "must be true or false");
    s.recovery = v->as_bool();
  }
  s.note = r.optional_string("note").value_or("");
  r.finish();
  return s;
}

}  // namespace

std::vector<analysis::ScriptStep> read_script(const boost::json::value& v, const std::string& path) {
  if (!v.is_array() || v.as_array().empty()) throw FieldError(path, "must be a non-empty array of steps");
  if (v.as_array().size() > 200) throw FieldError(path, "has more than 200 steps");
  std::vector<analysis::ScriptStep> out;
  for (std::size_t i = 0; i < v.as_array().size(); ++i) {
    out.push_back(read_step(FieldReader(v.as_array()[i], path + "[" + std::to_string(i) + "]")));
  }
  return out;
}

analysis::TrainerLoading read_loading(const boost::json::value& v, const std::string& path) {
  FieldReader r(v, path);
  analysis::TrainerLoading l;
  if (const auto* t = r.optional_value("tanks")) {
    if (!t->is_bool()) throw FieldError(r.path_of("tanks"), "must be true or false");
    l.tanks = t->as_bool();
  }
  l.external_fuel_lb = r.optional_number("external_fuel_lb").value_or(0.0);
  if (l.external_fuel_lb < 0.0) throw FieldError(r.path_of("external_fuel_lb"), "must not be negative");
  if (l.external_fuel_lb > 0.0 && !l.tanks) throw FieldError(r.path_of("external_fuel_lb"), "needs tanks");
  r.finish();
  return l;
}

analysis::TrainerStart read_start(const boost::json::value& v, const std::string& path) {
  FieldReader r(v, path);
  analysis::TrainerStart s;
  s.ias_kt = r.optional_number("ias_kt").value_or(s.ias_kt);
  s.altitude_ft = r.optional_number("altitude_ft").value_or(s.altitude_ft);
  s.psi_deg = r.optional_number("psi_deg").value_or(0.0);
  s.trim_deg = r.optional_number("trim_deg").value_or(0.0);
  if (!(s.ias_kt >= 40.0 && s.ias_kt <= 500.0)) throw FieldError(r.path_of("ias_kt"), "must be from 40 to 500 kt");
  if (!(s.altitude_ft >= 1000.0 && s.altitude_ft <= 60000.0)) {
    throw FieldError(r.path_of("altitude_ft"), "must be from 1000 to 60000 ft");
  }
  r.finish();
  return s;
}

analysis::TrainerFlightSpec read_flight_spec(const boost::json::value& v, const std::string& path) {
  FieldReader r(v, path);
  analysis::TrainerFlightSpec f;
  if (const auto* s = r.optional_value("start")) f.start = read_start(*s, r.path_of("start"));
  if (const auto* l = r.optional_value("loading")) f.loading = read_loading(*l, r.path_of("loading"));
  const auto* steps = r.optional_value("steps");
  if (steps == nullptr) throw FieldError(r.path_of("steps"), "is required");
  f.steps = read_script(*steps, r.path_of("steps"));
  f.duration_s = r.optional_number("duration_s").value_or(120.0);
  if (!(f.duration_s > 0.0 && f.duration_s <= 600.0))
    throw FieldError(r.path_of("duration_s"), "must be from 0 to 600 s");
  if (const auto* s = r.optional_value("stop_after_recovery_s")) {
    f.stop_after_recovery_s = s->is_null() ? std::nullopt : std::optional(r.number("stop_after_recovery_s"));
  }
  r.finish();
  return f;
}

analysis::TrainerCard read_trainer_card(const boost::json::value& v) {
  if (!v.is_object()) throw FieldError("", "a card must be an object");
  boost::json::object base = v.as_object();
  analysis::TrainerCard card;
  const auto* flights = v.as_object().if_contains("flights");
  if (flights == nullptr || !flights->is_object()) throw FieldError("flights", "must be an object of named flights");
  for (const auto& kv : flights->as_object()) {
    card.flights[std::string(kv.key())] = read_flight_spec(kv.value(), "flights." + std::string(kv.key()));
  }
  base.erase("flights");
  if (const auto* nc = v.as_object().if_contains("not_checkable")) {
    if (!nc->is_array()) throw FieldError("not_checkable", "must be an array");
    for (std::size_t i = 0; i < nc->as_array().size(); ++i) {
      FieldReader r(nc->as_array()[i], "not_checkable[" + std::to_string(i) + "]");
      card.not_checkable.push_back({r.string("item"), r.string("phrase"), r.string("why")});
      r.finish();
    }
    base.erase("not_checkable");
  }
  // The items as the spin test card has them, each with its flight.
  if (auto* items = base.if_contains("items"); items != nullptr && items->is_array()) {
    for (std::size_t i = 0; i < items->as_array().size(); ++i) {
      auto& item = items->as_array()[i];
      const auto* f = item.is_object() ? item.as_object().if_contains("flight") : nullptr;
      if (f == nullptr || !f->is_string()) {
        throw FieldError("items[" + std::to_string(i) + "].flight", "must name one of the card's flights");
      }
      card.item_flights.emplace_back(f->as_string());
      item.as_object().erase("flight");
    }
  }
  card.card = simulations::read_test_card(base);
  try {
    analysis::validate_trainer_card(card);
  } catch (const analysis::CardError& e) {
    throw FieldError(e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  return card;
}

boost::json::object to_json(const analysis::ScriptStep& s) {
  boost::json::object at;
  switch (s.trigger) {
    case analysis::TriggerKind::time:
      at["t_s"] = s.value;
      break;
    case analysis::TriggerKind::after:
      at["after_s"] = s.value;
      break;
    case analysis::TriggerKind::aoa_units:
      at["aoa_units"] = s.value;
      break;
    case analysis::TriggerKind::turns:
      at["turns"] = s.value;
      break;
    case analysis::TriggerKind::phase:
      at["phase"] = analysis::trainer_phase_name(s.phase);
      break;
    case analysis::TriggerKind::stopped:
      at["stopped"] = true;
      break;
  }
  boost::json::object o{{"at", std::move(at)}};
  if (s.delay_s > 0.0) o["delay_s"] = s.delay_s;
  if (s.ramp_s > 0.0) o["ramp_s"] = s.ramp_s;
  if (s.stick_longitudinal) o["stick_longitudinal"] = *s.stick_longitudinal;
  if (s.stick_lateral) o["stick_lateral"] = *s.stick_lateral;
  if (s.rudder) o["rudder"] = *s.rudder;
  if (s.trim_deg) o["trim_deg"] = *s.trim_deg;
  if (s.longitudinal) {
    o["technique"] = analysis::longitudinal_mode_name(*s.longitudinal);
    if (*s.longitudinal == analysis::LongitudinalMode::pull_out) o["pull_out_g"] = s.pull_out_g;
  }
  if (s.recovery) o["recovery"] = true;
  if (!s.note.empty()) o["note"] = s.note;
  return o;
}

boost::json::object to_json(const analysis::TrainerStart& s) {
  return {{"ias_kt", s.ias_kt}, {"altitude_ft", s.altitude_ft}, {"psi_deg", s.psi_deg}, {"trim_deg", s.trim_deg}};
}

boost::json::object to_json(const analysis::TrainerLoading& l) {
  return {{"tanks", l.tanks}, {"external_fuel_lb", l.external_fuel_lb}};
}

boost::json::object to_json(const analysis::TrainerFlightSpec& f) {
  boost::json::array steps;
  for (const auto& s : f.steps) steps.push_back(to_json(s));
  boost::json::object o{{"start", to_json(f.start)},
                        {"loading", to_json(f.loading)},
                        {"duration_s", f.duration_s},
                        {"steps", std::move(steps)}};
  o["stop_after_recovery_s"] = f.stop_after_recovery_s ? boost::json::value(*f.stop_after_recovery_s) : nullptr;
  return o;
}

boost::json::object to_json(const analysis::AcceptanceResult& r) {
  boost::json::array items;
  for (const auto& a : r.items) {
    boost::json::array checks;
    for (const auto& c : a.checks) {
      boost::json::object o{{"quantity", c.check.quantity}, {"seeds_passed", c.seeds_passed}};
      if (c.check.min) o["min"] = *c.check.min;
      if (c.check.max) o["max"] = *c.check.max;
      if (c.check.equals) o["equals"] = *c.check.equals;
      if (c.measured_min) o["measured_min"] = *c.measured_min;
      if (c.measured_max) o["measured_max"] = *c.measured_max;
      if (!c.first_failure.empty()) o["first_failure"] = c.first_failure;
      checks.push_back(std::move(o));
    }
    items.push_back({{"item", a.id},
                     {"test_item", a.test_item},
                     {"phase", a.phase},
                     {"flight", a.flight},
                     {"passed", a.passed},
                     {"seeds_passed", a.seeds_passed},
                     {"checks", std::move(checks)}});
  }
  boost::json::array seeds;
  for (auto s : r.seeds) seeds.push_back(s);
  boost::json::array nc;
  for (const auto& n : r.not_checkable) nc.push_back({{"item", n.item}, {"phrase", n.phrase}, {"why", n.why}});
  return {{"card", r.card},
          {"passed", r.passed},
          {"seeds", std::move(seeds)},
          {"items", std::move(items)},
          {"not_checkable", std::move(nc)},
          {"flights_flown", r.flights_flown},
          {"frames", r.frames}};
}

}  // namespace rotary::trainers

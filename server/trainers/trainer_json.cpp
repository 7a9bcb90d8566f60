#include "server/trainers/trainer_json.hpp"

#include <boost/json/array.hpp>

#include "server/json/analysis_json.hpp"
#include "server/json/field_reader.hpp"

namespace rotary::trainers {
namespace {

using analysis::Range;
using json::FieldError;
using json::FieldReader;

Range read_range(const boost::json::value& v, const std::string& path) {
  if (v.is_number()) {
    const double x = v.to_number<double>();
    return {x, x};
  }
  if (!v.is_array() || v.as_array().size() != 2 || !v.as_array()[0].is_number() || !v.as_array()[1].is_number()) {
    throw FieldError(path, "must be a number or [lo, hi]");
  }
  return {v.as_array()[0].to_number<double>(), v.as_array()[1].to_number<double>()};
}

Range range(FieldReader& r, std::string_view key) {
  const auto* v = r.optional_value(key);
  if (v == nullptr) throw FieldError(r.path_of(key), "is required");
  return read_range(*v, r.path_of(key));
}

std::optional<Range> optional_range(FieldReader& r, std::string_view key) {
  const auto* v = r.optional_value(key);
  if (v == nullptr) return std::nullopt;
  return read_range(*v, r.path_of(key));
}

boost::json::value to_json(const Range& r) {
  if (r.lo == r.hi) return r.lo;
  return boost::json::array{r.lo, r.hi};
}

void number(FieldReader& r, std::string_view key, double& out) { out = r.optional_number(key).value_or(out); }

analysis::OscillationSpec oscillation(FieldReader r) {
  analysis::OscillationSpec o;
  o.mean = range(r, "mean");
  o.amplitude = range(r, "amplitude");
  o.period_s = range(r, "period_s");
  r.finish();
  return o;
}

boost::json::object to_json(const analysis::OscillationSpec& o) {
  return {{"mean", to_json(o.mean)}, {"amplitude", to_json(o.amplitude)}, {"period_s", to_json(o.period_s)}};
}

template <class E, class NameFn>
E enum_of(FieldReader& r, std::string_view key, E fallback, std::initializer_list<E> values, NameFn name) {
  const auto text = r.optional_string(key);
  if (!text) return fallback;
  std::string allowed;
  for (E e : values) {
    if (name(e) == *text) return e;
    allowed += (allowed.empty() ? "" : ", ") + std::string(name(e));
  }
  throw FieldError(r.path_of(key), "must be one of " + allowed);
}

analysis::RecoveryRule rule(FieldReader r) {
  using analysis::ControlSense;
  using analysis::StickSense;
  analysis::RecoveryRule x;
  x.name = r.string("name");
  x.source = r.optional_string("source").value_or("");
  const auto senses = {ControlSense::any, ControlSense::with_spin, ControlSense::neutral, ControlSense::against_spin};
  x.rudder = enum_of(r, "rudder", ControlSense::any, senses, analysis::control_sense_name);
  x.lateral = enum_of(r, "lateral", ControlSense::any, senses, analysis::control_sense_name);
  x.longitudinal =
      enum_of(r, "longitudinal", StickSense::any,
              {StickSense::any, StickSense::aft, StickSense::neutral, StickSense::forward}, analysis::stick_sense_name);
  x.effect = enum_of(
      r, "effect", analysis::RecoveryEffect::recovers,
      {analysis::RecoveryEffect::recovers, analysis::RecoveryEffect::continues, analysis::RecoveryEffect::not_covered},
      analysis::recovery_effect_name);
  x.turns = optional_range(r, "turns");
  x.seconds = optional_range(r, "seconds");
  r.finish();
  return x;
}

boost::json::object to_json(const analysis::RecoveryRule& x) {
  boost::json::object o{{"name", x.name},
                        {"rudder", analysis::control_sense_name(x.rudder)},
                        {"lateral", analysis::control_sense_name(x.lateral)},
                        {"longitudinal", analysis::stick_sense_name(x.longitudinal)},
                        {"effect", analysis::recovery_effect_name(x.effect)}};
  if (!x.source.empty()) o["source"] = x.source;
  if (x.turns) o["turns"] = to_json(*x.turns);
  if (x.seconds) o["seconds"] = to_json(*x.seconds);
  return o;
}

}  // namespace

namespace {

analysis::ModeParameters mode(FieldReader r) {
  analysis::ModeParameters m;
  m.roll_s = range(r, "roll_s");
  m.entry_s = range(r, "entry_s");
  m.entry_turns = range(r, "entry_turns");
  m.entry_pitch_up_deg = range(r, "entry_pitch_up_deg");
  m.entry_pitch_down_deg = range(r, "entry_pitch_down_deg");
  m.incipient_phi_amplitude_deg = range(r, "incipient_phi_amplitude_deg");
  m.seconds_per_turn = range(r, "seconds_per_turn");
  m.turn_rate_amplitude_deg_s = optional_range(r, "turn_rate_amplitude_deg_s").value_or(Range{});
  m.theta_deg = oscillation(r.object("theta_deg"));
  m.alpha_deg = oscillation(r.object("alpha_deg"));
  m.ias_kt = oscillation(r.object("ias_kt"));
  m.ias_time_constant_s = range(r, "ias_time_constant_s");
  m.height_loss_per_turn_ft = range(r, "height_loss_per_turn_ft");
  m.phi_period_s = range(r, "phi_period_s");
  m.phi_amplitude_deg = range(r, "phi_amplitude_deg");
  number(r, "phi_amplitude_per_aileron", m.phi_amplitude_per_aileron);
  number(r, "phi_amplitude_per_kt", m.phi_amplitude_per_kt);
  number(r, "phi_amplitude_max_deg", m.phi_amplitude_max_deg);
  number(r, "forward_elevator_deg", m.forward_elevator_deg);
  number(r, "forward_phi_increase_deg", m.forward_phi_increase_deg);
  number(r, "forward_turn_rate_increase_deg_s", m.forward_turn_rate_increase_deg_s);
  const auto* rules = r.optional_value("recovery");
  if (rules == nullptr || !rules->is_array()) throw FieldError(r.path_of("recovery"), "must be an array of rules");
  for (std::size_t i = 0; i < rules->as_array().size(); ++i) {
    m.recovery.push_back(
        rule(FieldReader(rules->as_array()[i], r.path_of("recovery") + "[" + std::to_string(i) + "]")));
  }
  number(r, "stage_rate_deg_s", m.stage_rate_deg_s);
  m.final_stage_s = range(r, "final_stage_s");
  m.recovery_theta_deg = range(r, "recovery_theta_deg");
  m.recovery_alpha_deg = range(r, "recovery_alpha_deg");
  m.recovery_ias_kt = range(r, "recovery_ias_kt");
  r.finish();
  return m;
}

boost::json::object to_json(const analysis::ModeParameters& m) {
  boost::json::array rules;
  for (const auto& x : m.recovery) rules.push_back(to_json(x));
  return {{"roll_s", to_json(m.roll_s)},
          {"entry_s", to_json(m.entry_s)},
          {"entry_turns", to_json(m.entry_turns)},
          {"entry_pitch_up_deg", to_json(m.entry_pitch_up_deg)},
          {"entry_pitch_down_deg", to_json(m.entry_pitch_down_deg)},
          {"incipient_phi_amplitude_deg", to_json(m.incipient_phi_amplitude_deg)},
          {"seconds_per_turn", to_json(m.seconds_per_turn)},
          {"turn_rate_amplitude_deg_s", to_json(m.turn_rate_amplitude_deg_s)},
          {"theta_deg", to_json(m.theta_deg)},
          {"alpha_deg", to_json(m.alpha_deg)},
          {"ias_kt", to_json(m.ias_kt)},
          {"ias_time_constant_s", to_json(m.ias_time_constant_s)},
          {"height_loss_per_turn_ft", to_json(m.height_loss_per_turn_ft)},
          {"phi_period_s", to_json(m.phi_period_s)},
          {"phi_amplitude_deg", to_json(m.phi_amplitude_deg)},
          {"phi_amplitude_per_aileron", m.phi_amplitude_per_aileron},
          {"phi_amplitude_per_kt", m.phi_amplitude_per_kt},
          {"phi_amplitude_max_deg", m.phi_amplitude_max_deg},
          {"forward_elevator_deg", m.forward_elevator_deg},
          {"forward_phi_increase_deg", m.forward_phi_increase_deg},
          {"forward_turn_rate_increase_deg_s", m.forward_turn_rate_increase_deg_s},
          {"recovery", std::move(rules)},
          {"stage_rate_deg_s", m.stage_rate_deg_s},
          {"final_stage_s", to_json(m.final_stage_s)},
          {"recovery_theta_deg", to_json(m.recovery_theta_deg)},
          {"recovery_alpha_deg", to_json(m.recovery_alpha_deg)},
          {"recovery_ias_kt", to_json(m.recovery_ias_kt)}};
}

}  // namespace

namespace {

void read_gearing(FieldReader r, analysis::ControlGearing& g) {
  number(r, "elevator_max_deg", g.elevator_max_deg);
  number(r, "aileron_max_deg", g.aileron_max_deg);
  number(r, "rudder_max_deg", g.rudder_max_deg);
  number(r, "trim_min_deg", g.trim_min_deg);
  number(r, "trim_max_deg", g.trim_max_deg);
  number(r, "elevator_per_trim_deg", g.elevator_per_trim_deg);
  r.finish();
}

void read_instruments(FieldReader r, analysis::InstrumentScaling& k) {
  number(r, "aoa_units_offset", k.aoa_units_offset);
  number(r, "aoa_units_per_deg", k.aoa_units_per_deg);
  number(r, "aoa_units_max", k.aoa_units_max);
  number(r, "turn_needle_full_deg_s", k.turn_needle_full_deg_s);
  r.finish();
}

void read_entry(FieldReader r, analysis::EntryRule& e) {
  number(r, "aoa_units", e.aoa_units);
  number(r, "min_rudder", e.min_rudder);
  number(r, "min_aft_stick", e.min_aft_stick);
  number(r, "min_trim_deg", e.min_trim_deg);
  number(r, "aileron_entry", e.aileron_entry);
  e.gyration_s = range(r, "gyration_s");
  e.gyration_phi_amplitude_deg = range(r, "gyration_phi_amplitude_deg");
  r.finish();
}

void read_loading(FieldReader r, analysis::LoadingRule& l) {
  number(r, "classic_min_external_fuel_lb", l.classic_min_external_fuel_lb);
  if (const auto* v = r.optional_value("erect_needs_tanks")) {
    if (!v->is_bool()) throw FieldError(r.path_of("erect_needs_tanks"), "must be true or false");
    l.erect_needs_tanks = v->as_bool();
  }
  r.finish();
}

void read_jet(FieldReader r, analysis::JetAeroParameters& a) {
  for (auto [key, field] :
       std::initializer_list<std::pair<const char*, double*>>{{"cl_alpha_per_deg", &a.cl_alpha_per_deg},
                                                              {"alpha_zero_lift_deg", &a.alpha_zero_lift_deg},
                                                              {"alpha_stall_deg", &a.alpha_stall_deg},
                                                              {"cl_max", &a.cl_max},
                                                              {"cd0", &a.cd0},
                                                              {"induced_k", &a.induced_k},
                                                              {"cm0", &a.cm0},
                                                              {"cm_alpha_per_deg", &a.cm_alpha_per_deg},
                                                              {"cm_q", &a.cm_q},
                                                              {"cm_de_per_deg", &a.cm_de_per_deg},
                                                              {"roll_rate_max_deg_s", &a.roll_rate_max_deg_s},
                                                              {"roll_time_constant_s", &a.roll_time_constant_s},
                                                              {"idle_thrust_n", &a.idle_thrust_n}}) {
    number(r, key, *field);
  }
  r.finish();
}

boost::json::object jet_json(const analysis::JetAeroParameters& a) {
  return {{"cl_alpha_per_deg", a.cl_alpha_per_deg},
          {"alpha_zero_lift_deg", a.alpha_zero_lift_deg},
          {"alpha_stall_deg", a.alpha_stall_deg},
          {"cl_max", a.cl_max},
          {"cd0", a.cd0},
          {"induced_k", a.induced_k},
          {"cm0", a.cm0},
          {"cm_alpha_per_deg", a.cm_alpha_per_deg},
          {"cm_q", a.cm_q},
          {"cm_de_per_deg", a.cm_de_per_deg},
          {"roll_rate_max_deg_s", a.roll_rate_max_deg_s},
          {"roll_time_constant_s", a.roll_time_constant_s},
          {"idle_thrust_n", a.idle_thrust_n}};
}

// {"kind": "jet", "model": {…}} or {"kind": "sixdof", "aircraft_id": N, "aero": {…}}.
void read_normal_flight(FieldReader r, TrainerDocument& d) {
  const std::string kind = r.string("kind");
  if (kind == "jet") {
    d.parameters.normal_flight = analysis::NormalFlightKind::jet;
    if (r.has("model")) read_jet(r.object("model"), d.parameters.jet);
  } else if (kind == "sixdof") {
    d.parameters.normal_flight = analysis::NormalFlightKind::sixdof;
    d.aircraft_id = r.integer("aircraft_id");
    if (const auto* a = r.optional_value("aero")) d.aero = *a;
  } else {
    throw FieldError(r.path_of("kind"), "must be jet or sixdof");
  }
  r.finish();
}

}  // namespace

TrainerDocument read_trainer(const boost::json::value& v) {
  FieldReader r(v, "");
  TrainerDocument d;
  auto& p = d.parameters;
  p.name = json::read_name(r, "name", 200);
  p.notes = r.optional_string("notes").value_or("");
  p.reference = json::read_reference(r.object("reference"));
  p.mass_case = json::read_mass_case(r.object("mass_case"));
  number(r, "tank_empty_mass_lb", p.tank_empty_mass_lb);
  number(r, "external_fuel_max_lb", p.external_fuel_max_lb);
  read_normal_flight(r.object("normal_flight"), d);
  if (r.has("gearing")) read_gearing(r.object("gearing"), p.gearing);
  if (r.has("instruments")) read_instruments(r.object("instruments"), p.instruments);
  read_entry(r.object("entry"), p.entry);
  if (r.has("loading")) read_loading(r.object("loading"), p.loading);
  if (r.has("erect_spin")) p.erect_spin = mode(r.object("erect_spin"));
  if (r.has("diving_spiral")) p.diving_spiral = mode(r.object("diving_spiral"));
  if (const auto* s = r.optional_value("sources")) {
    if (!s->is_object()) throw FieldError("sources", "must be an object of field: source text");
    d.sources = s->as_object();
  }
  r.finish();
  try {
    analysis::validate_trainer(p);
  } catch (const analysis::TrainerParameterError& e) {
    throw FieldError(e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  return d;
}

boost::json::object to_json(const TrainerDocument& d) {
  const auto& p = d.parameters;
  boost::json::object normal;
  if (p.normal_flight == analysis::NormalFlightKind::jet) {
    normal = {{"kind", "jet"}, {"model", jet_json(p.jet)}};
  } else {
    normal = {{"kind", "sixdof"}, {"aircraft_id", d.aircraft_id.value_or(0)}};
    if (!d.aero.is_null()) normal["aero"] = d.aero;
  }
  const auto& g = p.gearing;
  const auto& k = p.instruments;
  const auto& e = p.entry;
  boost::json::object o{{"name", p.name},
                        {"reference", json::to_json(p.reference)},
                        {"mass_case", json::to_json(p.mass_case)},
                        {"tank_empty_mass_lb", p.tank_empty_mass_lb},
                        {"external_fuel_max_lb", p.external_fuel_max_lb},
                        {"normal_flight", std::move(normal)},
                        {"gearing",
                         {{"elevator_max_deg", g.elevator_max_deg},
                          {"aileron_max_deg", g.aileron_max_deg},
                          {"rudder_max_deg", g.rudder_max_deg},
                          {"trim_min_deg", g.trim_min_deg},
                          {"trim_max_deg", g.trim_max_deg},
                          {"elevator_per_trim_deg", g.elevator_per_trim_deg}}},
                        {"instruments",
                         {{"aoa_units_offset", k.aoa_units_offset},
                          {"aoa_units_per_deg", k.aoa_units_per_deg},
                          {"aoa_units_max", k.aoa_units_max},
                          {"turn_needle_full_deg_s", k.turn_needle_full_deg_s}}},
                        {"entry",
                         {{"aoa_units", e.aoa_units},
                          {"min_rudder", e.min_rudder},
                          {"min_aft_stick", e.min_aft_stick},
                          {"min_trim_deg", e.min_trim_deg},
                          {"aileron_entry", e.aileron_entry},
                          {"gyration_s", to_json(e.gyration_s)},
                          {"gyration_phi_amplitude_deg", to_json(e.gyration_phi_amplitude_deg)}}},
                        {"loading",
                         {{"classic_min_external_fuel_lb", p.loading.classic_min_external_fuel_lb},
                          {"erect_needs_tanks", p.loading.erect_needs_tanks}}}};
  if (!p.notes.empty()) o["notes"] = p.notes;
  if (p.erect_spin) o["erect_spin"] = to_json(*p.erect_spin);
  if (p.diving_spiral) o["diving_spiral"] = to_json(*p.diving_spiral);
  if (!d.sources.empty()) o["sources"] = d.sources;
  return o;
}

}  // namespace rotary::trainers

#include "server/trainers/trainer_flight_request.hpp"

#include <cmath>

#include "server/json/field_reader.hpp"
#include "server/simulations/aero_request.hpp"
#include "server/simulations/gtm_t2_aero.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/trainers/trainer_card_json.hpp"

namespace rotary::trainers {
namespace {

using json::FieldError;
using json::FieldReader;

analysis::SixDofParameters sixdof_of(store::Connection& c, const TrainerDocument& d, const std::string& field) {
  const store::Id aircraft_id = d.aircraft_id.value_or(0);
  const auto aircraft = store::find_aircraft(c, aircraft_id);
  if (!aircraft) throw FieldError(field, "the trainer's aircraft " + std::to_string(aircraft_id) + " is gone");
  analysis::SixDofParameters p;
  p.reference = aircraft->reference;
  p.mass_case = d.parameters.mass_case;
  if (d.aero.is_null()) {
    p.aero = simulations::gtm_t2_simulation_model();
  } else {
    FieldReader a(d.aero, "aero");
    p.aero = simulations::read_aero(c, a, aircraft_id);
  }
  return p;
}

// A knot's controls as pilot inputs: given as such, or from surface deflections
// through the trainer's gearing (trim 0).
// A knot's controls; `trim` is the knot's trim when it gives one, else the trim it
// is flown at (surfaces: the start's, the stick giving the rest of δe).
analysis::PilotControls knot_controls(FieldReader& k, const analysis::ControlGearing& g, double trim_deg,
                                      std::optional<double>& trim) {
  analysis::PilotControls c;
  const bool surfaces = k.has("de_deg") || k.has("da_deg") || k.has("dr_deg");
  const bool pilot = k.has("stick_longitudinal") || k.has("stick_lateral") || k.has("rudder") || k.has("trim_deg");
  if (surfaces && pilot) throw FieldError(k.path(), "give pilot inputs or surface deflections, not both");
  if (surfaces) {
    c.trim_deg = trim_deg;
    c.stick_longitudinal =
        -(k.optional_number("de_deg").value_or(0.0) + g.elevator_per_trim_deg * trim_deg) / g.elevator_max_deg;
    c.stick_lateral = -k.optional_number("da_deg").value_or(0.0) / g.aileron_max_deg;
    c.rudder = -k.optional_number("dr_deg").value_or(0.0) / g.rudder_max_deg;
  } else {
    c.stick_longitudinal = k.optional_number("stick_longitudinal").value_or(0.0);
    c.stick_lateral = k.optional_number("stick_lateral").value_or(0.0);
    c.rudder = k.optional_number("rudder").value_or(0.0);
    trim = k.optional_number("trim_deg");
    c.trim_deg = trim.value_or(trim_deg);
  }
  for (const auto& [name, v] :
       {std::pair{"stick_longitudinal / de_deg", c.stick_longitudinal},
        std::pair{"stick_lateral / da_deg", c.stick_lateral}, std::pair{"rudder / dr_deg", c.rudder}}) {
    if (!(std::abs(v) <= 1.0 + 1e-9)) {
      throw FieldError(k.path(), std::string(name) + " is beyond the control's full travel");
    }
  }
  return c;
}

}  // namespace

std::vector<analysis::ScriptStep> script_of_knots(const boost::json::value& knots, const std::string& path,
                                                  const analysis::ControlGearing& gearing,
                                                  std::optional<double> recovery_at_s, double trim_deg) {
  if (!knots.is_array() || knots.as_array().empty()) throw FieldError(path, "must be a non-empty array of knots");
  std::vector<analysis::ScriptStep> out;
  double last_t = -1.0;
  bool recovery_marked = false;
  for (std::size_t i = 0; i < knots.as_array().size(); ++i) {
    FieldReader k(knots.as_array()[i], path + "[" + std::to_string(i) + "]");
    const double t = k.number("t_s");
    if (!(t > last_t)) throw FieldError(k.path_of("t_s"), "knots must be in increasing time");
    std::optional<double> trim;
    const analysis::PilotControls c = knot_controls(k, gearing, trim_deg, trim);
    k.finish();
    analysis::ScriptStep s;
    // Reached at t from the knot before: the step starts there and ramps to t.
    s.trigger = analysis::TriggerKind::time;
    s.value = i == 0 ? t : last_t;
    s.ramp_s = i == 0 ? 0.0 : t - last_t;
    s.stick_longitudinal = c.stick_longitudinal;
    s.stick_lateral = c.stick_lateral;
    s.rudder = c.rudder;
    s.trim_deg = trim;  // none: the trim stays where it is
    if (recovery_at_s && !recovery_marked && s.value >= *recovery_at_s - 1e-9) {
      s.recovery = true;
      recovery_marked = true;
    }
    s.note = "knot " + std::to_string(i);
    out.push_back(s);
    last_t = t;
  }
  return out;
}

LoadedTrainer load_trainer(store::Connection& c, store::Id id, const std::string& field) {
  auto rec = store::find_trainer(c, id);
  if (!rec) throw FieldError(field, "trainer " + std::to_string(id) + " does not exist");
  LoadedTrainer t{*rec, read_trainer(json::parse_json_text(rec->parameters_json)), std::nullopt};
  if (t.document.parameters.normal_flight == analysis::NormalFlightKind::sixdof) {
    t.sixdof = sixdof_of(c, t.document, field);
  }
  return t;
}

bool is_trainer_request(const boost::json::value& body) {
  const auto* o = body.if_object();
  const auto* d = o != nullptr ? o->if_contains("dynamics") : nullptr;
  const auto* k = d != nullptr && d->is_object() ? d->as_object().if_contains("kind") : nullptr;
  return k != nullptr && k->is_string() && k->as_string() == "trainer";
}

simulations::PreparedSimulation prepare_trainer_flight(store::Connection& c, const boost::json::value& body) {
  FieldReader r(body, "");
  FieldReader d = r.object("dynamics");
  (void)d.string("kind");
  auto trainer = load_trainer(c, d.integer("trainer_id"), "dynamics.trainer_id");
  auto job = std::make_shared<simulations::TrainerFlightJob>();
  job->trainer_id = trainer.record.id;
  job->parameters = trainer.document.parameters;
  job->sixdof = trainer.sixdof;
  const auto seed = d.optional_integer("seed").value_or(1);
  if (seed < 0) throw FieldError("dynamics.seed", "must not be negative");
  job->seed = static_cast<std::uint64_t>(seed);
  if (const auto* l = d.optional_value("loading")) job->spec.loading = read_loading(*l, "dynamics.loading");
  d.finish();
  if (const auto* s = r.optional_value("start")) job->spec.start = read_start(*s, "start");
  const auto recovery_at = r.optional_number("recovery_at_s");
  const auto* script = r.optional_value("script");
  const auto* controls = r.optional_value("controls");
  if ((script == nullptr) == (controls == nullptr)) throw FieldError("script", "give a script or controls (knots)");
  job->spec.steps = script != nullptr ? read_script(*script, "script")
                                      : script_of_knots(*controls, "controls", job->parameters.gearing, recovery_at,
                                                        job->spec.start.trim_deg);
  if (script != nullptr && recovery_at) throw FieldError("recovery_at_s", "a script marks its recovery step itself");
  job->spec.duration_s = r.optional_number("duration_s").value_or(120.0);
  if (!(job->spec.duration_s > 0.0 && job->spec.duration_s <= 600.0)) {
    throw FieldError("duration_s", "must be from 0 to 600 s");
  }
  if (const auto* s = r.optional_value("stop_after_recovery_s")) {
    job->spec.stop_after_recovery_s = s->is_null() ? std::nullopt : std::optional(r.number("stop_after_recovery_s"));
  }
  r.finish();
  simulations::PreparedSimulation out;
  out.aircraft_id = trainer.record.aircraft_id;
  out.trainer = std::move(job);
  return out;
}

simulations::PreparedSimulation prepare_any_simulation(store::Connection& c, const boost::json::value& body) {
  return is_trainer_request(body) ? prepare_trainer_flight(c, body) : simulations::prepare_simulation(c, body);
}

simulations::PreparedSimulation prepare_any_simulation_text(store::Connection& c, const std::string& text) {
  return prepare_any_simulation(c, json::parse_json_text(text));
}

}  // namespace rotary::trainers

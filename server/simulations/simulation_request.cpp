#include "server/simulations/simulation_request.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/simulation/glide_trim.hpp"
#include "analysis/text/number_text.hpp"
#include "server/json/analysis_json.hpp"
#include "server/json/field_reader.hpp"
#include "server/runs/prediction_service.hpp"
#include "server/simulations/aero_request.hpp"
#include "server/simulations/gtm_t2_aero.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"

namespace rotary::simulations {
namespace {

using store::Id;

constexpr double max_duration_s = 600.0;
constexpr double max_rows = 200'000;

double bounded(json::FieldReader& r, std::string_view key, double fallback, double lo, double hi, const char* what) {
  const double v = r.optional_number(key).value_or(fallback);
  if (!(v >= lo && v <= hi)) throw json::FieldError(r.path_of(key), std::string("must be ") + what);
  return v;
}

analysis::MassCase mass_case_of(store::Connection& c, json::FieldReader& r, Id aircraft_id) {
  if (const auto* inline_mc = r.optional_value("mass_case"))
    return json::read_mass_case(json::FieldReader(*inline_mc, "mass_case"));
  const auto cases = store::list_mass_cases(c, aircraft_id);
  if (const auto id = r.optional_integer("mass_case_id")) {
    for (const auto& m : cases) {
      if (m.id == *id) return m.mass_case;
    }
    throw json::FieldError("mass_case_id",
                           "aircraft " + std::to_string(aircraft_id) + " has no mass case " + std::to_string(*id));
  }
  if (cases.size() == 1) return cases.front().mass_case;
  throw json::FieldError("mass_case_id", "aircraft " + std::to_string(aircraft_id) + " has " +
                                             std::to_string(cases.size()) + " mass cases: say which");
}

analysis::AeroModelPtr aero_of(store::Connection& c, json::FieldReader& r, Id aircraft_id) {
  const auto* v = r.optional_value("aero");
  if (v == nullptr) return gtm_t2_simulation_model();
  json::FieldReader a(*v, "aero");
  return read_aero(c, a, aircraft_id);
}

analysis::ControlSchedule controls_of(json::FieldReader& r, const analysis::ControlSetting& fallback) {
  const auto* v = r.optional_value("controls");
  if (v == nullptr) return analysis::ControlSchedule::held(fallback);
  if (!v->is_array() || v->as_array().empty()) throw json::FieldError("controls", "must be a non-empty array of knots");
  std::vector<analysis::ControlKnot> knots;
  const auto& arr = v->as_array();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    json::FieldReader k(arr[i], "controls[" + std::to_string(i) + "]");
    analysis::ControlKnot knot;
    knot.t_s = k.number("t_s");
    knot.controls = {bounded(k, "de_deg", 0.0, -90, 90, "within ±90"), bounded(k, "da_deg", 0.0, -90, 90, "within ±90"),
                     bounded(k, "dr_deg", 0.0, -90, 90, "within ±90")};
    k.finish();
    if (!knots.empty() && !(knot.t_s > knots.back().t_s)) {
      throw json::FieldError(k.path_of("t_s"), "knots must be in increasing time");
    }
    knots.push_back(knot);
  }
  return analysis::ControlSchedule(std::move(knots));
}

analysis::InitialState initial_on_mode(store::Connection& c, json::FieldReader& i,
                                       const store::AircraftRecord& aircraft, const analysis::MassCase& mc,
                                       analysis::ControlSetting& controls) {
  const Id dataset = i.integer("dataset_id");
  const std::string direction = i.optional_string("direction").value_or("right");
  if (direction != "right" && direction != "left")
    throw json::FieldError(i.path_of("direction"), "must be right or left");
  const double altitude = bounded(i, "altitude_m", mc.altitude_m, -1000, 20000, "an altitude from -1000 to 20000 m");
  const double psi = i.optional_number("psi_deg").value_or(0.0);
  const auto d = store::find_dataset(c, dataset);
  if (!d || d->aircraft_id != aircraft.id) {
    throw json::FieldError(i.path_of("dataset_id"),
                           "aircraft " + std::to_string(aircraft.id) + " has no dataset " + std::to_string(dataset));
  }
  auto in = runs::prediction_inputs(c, dataset, mc);
  if (!in) throw json::FieldError(i.path_of("dataset_id"), "the dataset has no points");
  in->mass_case.altitude_m = altitude;
  const auto prediction = analysis::predict_spins(*in);
  const auto want = direction == "right" ? analysis::SpinDirection::right : analysis::SpinDirection::left;
  for (const auto& m : prediction.modes) {
    if (m.direction != want || !m.stable) continue;
    controls = d->controls;  // the dataset's controls, held, unless a schedule is given
    return analysis::initial_state_on_mode(m, aircraft.reference, altitude, psi);
  }
  throw json::FieldError(i.path_of("dataset_id"), "dataset " + std::to_string(dataset) + " has no stable " + direction +
                                                      " spin with this mass case");
}

analysis::InitialState initial_trimmed(json::FieldReader& i, const store::AircraftRecord& aircraft,
                                       const analysis::MassCase& mc, const analysis::AeroModelPtr& aero,
                                       analysis::ControlSetting& controls) {
  analysis::GlideTrimInputs t;
  t.reference = aircraft.reference;
  t.mass_case = mc;
  t.aero = aero;
  t.velocity_m_s = bounded(i, "velocity_m_s", 0.0, 1.0, 400.0, "an airspeed from 1 to 400 m/s");
  t.altitude_m = bounded(i, "altitude_m", mc.altitude_m, -1000, 20000, "an altitude from -1000 to 20000 m");
  const double psi = i.optional_number("psi_deg").value_or(0.0);
  const auto trim = analysis::trim_glide(t);
  if (!trim) throw json::FieldError(i.path_of("velocity_m_s"), "no wings-level glide trims at this airspeed");
  controls = {trim->de_deg, 0.0, 0.0};
  return analysis::initial_state_from_trim(*trim, t, psi);
}

analysis::InitialState initial_state(json::FieldReader& i) {
  analysis::InitialState s;
  s.altitude_m = bounded(i, "altitude_m", 0.0, -1000, 20000, "an altitude from -1000 to 20000 m");
  s.velocity_m_s = bounded(i, "velocity_m_s", 0.0, 1.0, 400.0, "an airspeed from 1 to 400 m/s");
  s.alpha_deg = bounded(i, "alpha_deg", 0.0, -180, 180, "within ±180");
  s.beta_deg = bounded(i, "beta_deg", 0.0, -90, 90, "within ±90");
  s.phi_deg = bounded(i, "phi_deg", 0.0, -180, 180, "within ±180");
  s.theta_deg = bounded(i, "theta_deg", 0.0, -90, 90, "within ±90");
  s.psi_deg = bounded(i, "psi_deg", 0.0, -360, 360, "within ±360");
  // 20 rad/s is over 1100°/s: ten times the roll rate of a violent spin.
  s.p_rad_s = bounded(i, "p_rad_s", 0.0, -20, 20, "within ±20 rad/s");
  s.q_rad_s = bounded(i, "q_rad_s", 0.0, -20, 20, "within ±20 rad/s");
  s.r_rad_s = bounded(i, "r_rad_s", 0.0, -20, 20, "within ±20 rad/s");
  return s;
}

// What ends the run besides its duration: the data's edge (when asked) and the ground.
void stop_options(json::FieldReader& r, analysis::SimulationInputs& in) {
  const std::string outside = r.optional_string("outside_data").value_or("continue");
  if (outside != "continue" && outside != "stop") throw json::FieldError("outside_data", "must be continue or stop");
  in.outside_data = outside == "stop" ? analysis::OutsideData::stop : analysis::OutsideData::continue_flagged;
  // Sea level unless the start is lower (a field below sea level, or a request
  // stored before the ground existed): then the start's altitude.
  const double ground = bounded(r, "ground_altitude_m", std::min(0.0, in.initial.altitude_m), -1000, 20000,
                                "an altitude from -1000 to 20000 m");
  if (in.initial.altitude_m < ground) {
    throw json::FieldError("ground_altitude_m", "is above the start (" +
                                                    analysis::format_shortest(in.initial.altitude_m) +
                                                    " m): the simulation would begin underground");
  }
  in.ground_altitude_m = ground;
}

}  // namespace

PreparedSimulation prepare_simulation(store::Connection& c, const boost::json::value& body) {
  json::FieldReader r(body, "");
  PreparedSimulation out;
  const Id aircraft_id = r.integer("aircraft_id");
  out.aircraft_id = aircraft_id;
  const auto aircraft = store::find_aircraft(c, aircraft_id);
  if (!aircraft) throw json::FieldError("aircraft_id", "aircraft " + std::to_string(aircraft_id) + " does not exist");
  auto& in = out.inputs;
  in.reference = aircraft->reference;
  in.mass_case = mass_case_of(c, r, aircraft->id);
  in.aero = aero_of(c, r, aircraft->id);
  in.duration_s = bounded(r, "duration_s", 30.0, 0.01, max_duration_s, "from 0.01 to 600 s");
  const std::string stepper = r.optional_string("stepper").value_or("rk4");
  if (stepper != "rk4" && stepper != "dopri5") throw json::FieldError("stepper", "must be rk4 or dopri5");
  in.stepper = stepper == "rk4" ? analysis::Stepper::rk4 : analysis::Stepper::dopri5;
  in.step_s = bounded(r, "step_s", 1.0 / 120.0, 1e-4, 0.1, "from 0.0001 to 0.1 s");
  // RK4 records whole steps, so no finer than its step; DOPRI5's dense output can be
  // read anywhere, and its steps are its own (step_s does not apply to it).
  if (in.stepper == analysis::Stepper::rk4) {
    in.output_interval_s = bounded(r, "output_interval_s", 0.05, in.step_s, in.duration_s, "from step_s to duration_s");
  } else {
    in.output_interval_s = bounded(r, "output_interval_s", 0.05, 1e-4, in.duration_s, "from 0.0001 s to duration_s");
  }
  in.filter_time_constant_s = bounded(r, "filter_time_constant_s", 0.5, 1e-3, 10.0, "from 0.001 to 10 s");
  // RK4 records every n-th step, n = round(output / step): that is the interval to count rows by.
  const double effective_output_s = in.stepper == analysis::Stepper::rk4
                                        ? std::max(1.0, std::round(in.output_interval_s / in.step_s)) * in.step_s
                                        : in.output_interval_s;
  if (in.duration_s / effective_output_s > max_rows) {
    throw json::FieldError("output_interval_s", "would give more than 200000 rows");
  }
  if (const auto t = r.optional_number("recovery_at_s")) {
    if (!(*t >= 0.0 && *t <= in.duration_s)) throw json::FieldError("recovery_at_s", "must be within the duration");
    out.recovery_at_s = *t;
  }

  json::FieldReader i = r.object("initial");
  const std::string kind = i.string("kind");
  analysis::ControlSetting held{};
  if (kind == "mode") {
    in.initial = initial_on_mode(c, i, *aircraft, in.mass_case, held);
  } else if (kind == "trim") {
    in.initial = initial_trimmed(i, *aircraft, in.mass_case, in.aero, held);
  } else if (kind == "state") {
    in.initial = initial_state(i);
  } else {
    throw json::FieldError("initial.kind", "must be mode, trim or state");
  }
  i.finish();
  in.controls = controls_of(r, held);
  stop_options(r, in);
  r.finish();
  return out;
}

PreparedSimulation prepare_simulation_text(store::Connection& c, const std::string& request_json) {
  return prepare_simulation(c, json::parse_json_text(request_json));
}

}  // namespace rotary::simulations

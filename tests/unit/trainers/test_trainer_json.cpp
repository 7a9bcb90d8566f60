// Trainer parameter sets and cards as JSON (server/trainers/trainer_json.hpp,
// trainer_card_json.hpp; docs/TRAINER.md): data/trainers/ta4j.json read, written
// and read again to the same parameters; every member of the file kept; bad input
// refused with json::FieldError naming the member by its JSON path.
#include <gtest/gtest.h>

#include <boost/json.hpp>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "server/json/input_error.hpp"
#include "server/trainers/trainer_card_json.hpp"
#include "server/trainers/trainer_json.hpp"
#include "tests/unit/trainers/trainer_test_data.hpp"

namespace rotary::trainer_json_tests {

using analysis::ModeParameters;
using analysis::OscillationSpec;
using analysis::Range;
using analysis::RecoveryRule;
using analysis::TrainerParameters;

using trainer_test::load_json;

const boost::json::value& ta4j_json() {
  static const boost::json::value v = load_json("data/trainers/ta4j.json");
  return v;
}

// Bit-equal doubles: a round trip loses nothing.
#define ROTARY_EXPECT_SAME_DOUBLE(a, b, what) \
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b)) << (what) << ": " << (a) << " vs " << (b)

void expect_same(const Range& a, const Range& b, const std::string& f) {
  ROTARY_EXPECT_SAME_DOUBLE(a.lo, b.lo, f + ".lo");
  ROTARY_EXPECT_SAME_DOUBLE(a.hi, b.hi, f + ".hi");
}

void expect_same(const std::optional<Range>& a, const std::optional<Range>& b, const std::string& f) {
  ASSERT_EQ(a.has_value(), b.has_value()) << f;
  if (a) expect_same(*a, *b, f);
}

void expect_same(const OscillationSpec& a, const OscillationSpec& b, const std::string& f) {
  expect_same(a.mean, b.mean, f + ".mean");
  expect_same(a.amplitude, b.amplitude, f + ".amplitude");
  expect_same(a.period_s, b.period_s, f + ".period_s");
}

void expect_same(const RecoveryRule& a, const RecoveryRule& b, const std::string& f) {
  EXPECT_EQ(a.name, b.name) << f;
  EXPECT_EQ(a.source, b.source) << f;
  EXPECT_EQ(a.rudder, b.rudder) << f;
  EXPECT_EQ(a.lateral, b.lateral) << f;
  EXPECT_EQ(a.longitudinal, b.longitudinal) << f;
  EXPECT_EQ(a.effect, b.effect) << f;
  expect_same(a.turns, b.turns, f + ".turns");
  expect_same(a.seconds, b.seconds, f + ".seconds");
}

void expect_same(const ModeParameters& a, const ModeParameters& b, const std::string& f) {
  expect_same(a.roll_s, b.roll_s, f + ".roll_s");
  expect_same(a.entry_s, b.entry_s, f + ".entry_s");
  expect_same(a.entry_turns, b.entry_turns, f + ".entry_turns");
  expect_same(a.entry_pitch_up_deg, b.entry_pitch_up_deg, f + ".entry_pitch_up_deg");
  expect_same(a.entry_pitch_down_deg, b.entry_pitch_down_deg, f + ".entry_pitch_down_deg");
  expect_same(a.incipient_phi_amplitude_deg, b.incipient_phi_amplitude_deg, f + ".incipient_phi_amplitude_deg");
  expect_same(a.seconds_per_turn, b.seconds_per_turn, f + ".seconds_per_turn");
  expect_same(a.turn_rate_amplitude_deg_s, b.turn_rate_amplitude_deg_s, f + ".turn_rate_amplitude_deg_s");
  expect_same(a.theta_deg, b.theta_deg, f + ".theta_deg");
  expect_same(a.alpha_deg, b.alpha_deg, f + ".alpha_deg");
  expect_same(a.ias_kt, b.ias_kt, f + ".ias_kt");
  expect_same(a.ias_time_constant_s, b.ias_time_constant_s, f + ".ias_time_constant_s");
  expect_same(a.height_loss_per_turn_ft, b.height_loss_per_turn_ft, f + ".height_loss_per_turn_ft");
  expect_same(a.phi_period_s, b.phi_period_s, f + ".phi_period_s");
  expect_same(a.phi_amplitude_deg, b.phi_amplitude_deg, f + ".phi_amplitude_deg");
  ROTARY_EXPECT_SAME_DOUBLE(a.phi_amplitude_per_aileron, b.phi_amplitude_per_aileron, f + ".phi_amplitude_per_aileron");
  ROTARY_EXPECT_SAME_DOUBLE(a.phi_amplitude_per_kt, b.phi_amplitude_per_kt, f + ".phi_amplitude_per_kt");
  ROTARY_EXPECT_SAME_DOUBLE(a.phi_amplitude_max_deg, b.phi_amplitude_max_deg, f + ".phi_amplitude_max_deg");
  ROTARY_EXPECT_SAME_DOUBLE(a.forward_elevator_deg, b.forward_elevator_deg, f + ".forward_elevator_deg");
  ROTARY_EXPECT_SAME_DOUBLE(a.forward_phi_increase_deg, b.forward_phi_increase_deg, f + ".forward_phi_increase_deg");
  ROTARY_EXPECT_SAME_DOUBLE(a.forward_turn_rate_increase_deg_s, b.forward_turn_rate_increase_deg_s,
                            f + ".forward_turn_rate_increase_deg_s");
  ASSERT_EQ(a.recovery.size(), b.recovery.size()) << f;
  for (std::size_t i = 0; i < a.recovery.size(); ++i) {
    expect_same(a.recovery[i], b.recovery[i], f + ".recovery[" + std::to_string(i) + "]");
  }
  ROTARY_EXPECT_SAME_DOUBLE(a.stage_rate_deg_s, b.stage_rate_deg_s, f + ".stage_rate_deg_s");
  expect_same(a.final_stage_s, b.final_stage_s, f + ".final_stage_s");
  expect_same(a.recovery_theta_deg, b.recovery_theta_deg, f + ".recovery_theta_deg");
  expect_same(a.recovery_alpha_deg, b.recovery_alpha_deg, f + ".recovery_alpha_deg");
  expect_same(a.recovery_ias_kt, b.recovery_ias_kt, f + ".recovery_ias_kt");
}

void expect_same(const TrainerParameters& a, const TrainerParameters& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.notes, b.notes);
  ROTARY_EXPECT_SAME_DOUBLE(a.reference.span_m, b.reference.span_m, "reference.span_m");
  ROTARY_EXPECT_SAME_DOUBLE(a.reference.area_m2, b.reference.area_m2, "reference.area_m2");
  ROTARY_EXPECT_SAME_DOUBLE(a.reference.chord_m, b.reference.chord_m, "reference.chord_m");
  ROTARY_EXPECT_SAME_DOUBLE(a.reference.mrc_x_frac_chord, b.reference.mrc_x_frac_chord, "reference.mrc_x_frac_chord");
  EXPECT_EQ(a.mass_case.name, b.mass_case.name);
  ROTARY_EXPECT_SAME_DOUBLE(a.mass_case.mass_kg, b.mass_case.mass_kg, "mass_case.mass_kg");
  ROTARY_EXPECT_SAME_DOUBLE(a.mass_case.ixx_kg_m2, b.mass_case.ixx_kg_m2, "mass_case.ixx_kg_m2");
  ROTARY_EXPECT_SAME_DOUBLE(a.mass_case.iyy_kg_m2, b.mass_case.iyy_kg_m2, "mass_case.iyy_kg_m2");
  ROTARY_EXPECT_SAME_DOUBLE(a.mass_case.izz_kg_m2, b.mass_case.izz_kg_m2, "mass_case.izz_kg_m2");
  ROTARY_EXPECT_SAME_DOUBLE(a.mass_case.ixz_kg_m2, b.mass_case.ixz_kg_m2, "mass_case.ixz_kg_m2");
  ROTARY_EXPECT_SAME_DOUBLE(a.mass_case.cg_x_frac_chord, b.mass_case.cg_x_frac_chord, "mass_case.cg_x_frac_chord");
  ROTARY_EXPECT_SAME_DOUBLE(a.mass_case.altitude_m, b.mass_case.altitude_m, "mass_case.altitude_m");
  ROTARY_EXPECT_SAME_DOUBLE(a.tank_empty_mass_lb, b.tank_empty_mass_lb, "tank_empty_mass_lb");
  ROTARY_EXPECT_SAME_DOUBLE(a.external_fuel_max_lb, b.external_fuel_max_lb, "external_fuel_max_lb");
  EXPECT_EQ(a.normal_flight, b.normal_flight);
  const auto& ja = a.jet;
  const auto& jb = b.jet;
  ROTARY_EXPECT_SAME_DOUBLE(ja.cl_alpha_per_deg, jb.cl_alpha_per_deg, "jet.cl_alpha_per_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ja.alpha_zero_lift_deg, jb.alpha_zero_lift_deg, "jet.alpha_zero_lift_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ja.alpha_stall_deg, jb.alpha_stall_deg, "jet.alpha_stall_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ja.cl_max, jb.cl_max, "jet.cl_max");
  ROTARY_EXPECT_SAME_DOUBLE(ja.cd0, jb.cd0, "jet.cd0");
  ROTARY_EXPECT_SAME_DOUBLE(ja.induced_k, jb.induced_k, "jet.induced_k");
  ROTARY_EXPECT_SAME_DOUBLE(ja.cm0, jb.cm0, "jet.cm0");
  ROTARY_EXPECT_SAME_DOUBLE(ja.cm_alpha_per_deg, jb.cm_alpha_per_deg, "jet.cm_alpha_per_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ja.cm_q, jb.cm_q, "jet.cm_q");
  ROTARY_EXPECT_SAME_DOUBLE(ja.cm_de_per_deg, jb.cm_de_per_deg, "jet.cm_de_per_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ja.roll_rate_max_deg_s, jb.roll_rate_max_deg_s, "jet.roll_rate_max_deg_s");
  ROTARY_EXPECT_SAME_DOUBLE(ja.roll_time_constant_s, jb.roll_time_constant_s, "jet.roll_time_constant_s");
  ROTARY_EXPECT_SAME_DOUBLE(ja.idle_thrust_n, jb.idle_thrust_n, "jet.idle_thrust_n");
  const auto& ga = a.gearing;
  const auto& gb = b.gearing;
  ROTARY_EXPECT_SAME_DOUBLE(ga.elevator_max_deg, gb.elevator_max_deg, "gearing.elevator_max_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ga.aileron_max_deg, gb.aileron_max_deg, "gearing.aileron_max_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ga.rudder_max_deg, gb.rudder_max_deg, "gearing.rudder_max_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ga.trim_min_deg, gb.trim_min_deg, "gearing.trim_min_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ga.trim_max_deg, gb.trim_max_deg, "gearing.trim_max_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ga.elevator_per_trim_deg, gb.elevator_per_trim_deg, "gearing.elevator_per_trim_deg");
  const auto& ka = a.instruments;
  const auto& kb = b.instruments;
  ROTARY_EXPECT_SAME_DOUBLE(ka.aoa_units_offset, kb.aoa_units_offset, "instruments.aoa_units_offset");
  ROTARY_EXPECT_SAME_DOUBLE(ka.aoa_units_per_deg, kb.aoa_units_per_deg, "instruments.aoa_units_per_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ka.aoa_units_max, kb.aoa_units_max, "instruments.aoa_units_max");
  ROTARY_EXPECT_SAME_DOUBLE(ka.turn_needle_full_deg_s, kb.turn_needle_full_deg_s, "instruments.turn_needle_full_deg_s");
  const auto& ea = a.entry;
  const auto& eb = b.entry;
  ROTARY_EXPECT_SAME_DOUBLE(ea.aoa_units, eb.aoa_units, "entry.aoa_units");
  ROTARY_EXPECT_SAME_DOUBLE(ea.min_rudder, eb.min_rudder, "entry.min_rudder");
  ROTARY_EXPECT_SAME_DOUBLE(ea.min_aft_stick, eb.min_aft_stick, "entry.min_aft_stick");
  ROTARY_EXPECT_SAME_DOUBLE(ea.min_trim_deg, eb.min_trim_deg, "entry.min_trim_deg");
  ROTARY_EXPECT_SAME_DOUBLE(ea.aileron_entry, eb.aileron_entry, "entry.aileron_entry");
  expect_same(ea.gyration_s, eb.gyration_s, "entry.gyration_s");
  expect_same(ea.gyration_phi_amplitude_deg, eb.gyration_phi_amplitude_deg, "entry.gyration_phi_amplitude_deg");
  ROTARY_EXPECT_SAME_DOUBLE(a.loading.classic_min_external_fuel_lb, b.loading.classic_min_external_fuel_lb,
                            "loading.classic_min_external_fuel_lb");
  EXPECT_EQ(a.loading.erect_needs_tanks, b.loading.erect_needs_tanks);
  ASSERT_EQ(a.erect_spin.has_value(), b.erect_spin.has_value());
  if (a.erect_spin) expect_same(*a.erect_spin, *b.erect_spin, "erect_spin");
  ASSERT_EQ(a.diving_spiral.has_value(), b.diving_spiral.has_value());
  if (a.diving_spiral) expect_same(*a.diving_spiral, *b.diving_spiral, "diving_spiral");
}

// Every member of `given` is in `written` with the same value (numbers compared as
// doubles: 2 and 2.0 are the same figure; a range given as one number is [x, x]).
void expect_contains(const boost::json::value& written, const boost::json::value& given, const std::string& path) {
  if (given.is_number()) {
    ASSERT_TRUE(written.is_number()) << path << " written as " << boost::json::serialize(written);
    EXPECT_EQ(written.to_number<double>(), given.to_number<double>()) << path;
  } else if (given.is_object()) {
    ASSERT_TRUE(written.is_object()) << path;
    for (const auto& kv : given.as_object()) {
      const std::string p = path.empty() ? std::string(kv.key()) : path + "." + std::string(kv.key());
      const auto* w = written.as_object().if_contains(kv.key());
      ASSERT_NE(w, nullptr) << p << " is not written back";
      expect_contains(*w, kv.value(), p);
    }
  } else if (given.is_array()) {
    ASSERT_TRUE(written.is_array()) << path;
    ASSERT_EQ(written.as_array().size(), given.as_array().size()) << path;
    for (std::size_t i = 0; i < given.as_array().size(); ++i) {
      expect_contains(written.as_array()[i], given.as_array()[i], path + "[" + std::to_string(i) + "]");
    }
  } else {
    EXPECT_EQ(written, given) << path;
  }
}

// The FieldError `read` throws on `doc` after `edit`: its field, and its message.
json::FieldError error_of(const std::function<void(boost::json::object&)>& edit,
                          const std::function<void(const boost::json::value&)>& read,
                          const boost::json::value& doc = ta4j_json()) {
  boost::json::value v = doc;
  edit(v.as_object());
  try {
    read(v);
  } catch (const json::FieldError& e) {
    return e;
  }
  throw std::runtime_error("no FieldError for the edited document");
}

json::FieldError trainer_error(const std::function<void(boost::json::object&)>& edit) {
  return error_of(edit, [](const boost::json::value& v) { (void)trainers::read_trainer(v); });
}

boost::json::object& at(boost::json::object& o, std::initializer_list<const char*> keys) {
  boost::json::object* cur = &o;
  for (const char* k : keys) cur = &cur->at(k).as_object();
  return *cur;
}

boost::json::object& rule(boost::json::object& o, std::size_t i) {
  return at(o, {"erect_spin"}).at("recovery").as_array().at(i).as_object();
}

// --- The TA-4J parameter set -------------------------------------------------------------

TEST(TrainerJson, ReadsTheTa4jFileAndWritesEveryMemberBack) {
  const auto doc = trainers::read_trainer(ta4j_json());
  const auto& p = doc.parameters;
  ASSERT_TRUE(p.erect_spin.has_value());
  ASSERT_TRUE(p.diving_spiral.has_value());
  EXPECT_EQ(p.normal_flight, analysis::NormalFlightKind::jet);
  const auto& file_rules = ta4j_json().at("erect_spin").at("recovery").as_array();
  EXPECT_EQ(p.erect_spin->recovery.size(), file_rules.size());
  const boost::json::value written = trainers::to_json(doc);
  expect_contains(written, ta4j_json(), "");
}

TEST(TrainerJson, RoundTripGivesTheSameParameters) {
  const auto first = trainers::read_trainer(ta4j_json());
  const boost::json::value written = trainers::to_json(first);
  const auto second = trainers::read_trainer(written);
  expect_same(first.parameters, second.parameters);
  EXPECT_EQ(first.sources, second.sources);
  EXPECT_EQ(trainers::to_json(second), written.as_object());
  // Through the text as well (numbers in their shortest round-trip form).
  const auto third = trainers::read_trainer(boost::json::parse(boost::json::serialize(written)));
  expect_same(first.parameters, third.parameters);
}

// Defaults the file leaves out are written and read back as they were.
TEST(TrainerJson, OmittedOptionalMembersTakeTheirDefaultsAndRoundTrip) {
  boost::json::value v = ta4j_json();
  auto& o = v.as_object();
  o.erase("gearing");
  o.erase("instruments");
  o.erase("loading");
  at(o, {"diving_spiral"}).erase("turn_rate_amplitude_deg_s");
  const auto doc = trainers::read_trainer(v);
  const analysis::ControlGearing gearing;
  EXPECT_EQ(doc.parameters.gearing.elevator_max_deg, gearing.elevator_max_deg);
  EXPECT_EQ(doc.parameters.instruments.aoa_units_max, analysis::InstrumentScaling{}.aoa_units_max);
  EXPECT_EQ(doc.parameters.loading.classic_min_external_fuel_lb, analysis::LoadingRule{}.classic_min_external_fuel_lb);
  EXPECT_EQ(doc.parameters.diving_spiral->turn_rate_amplitude_deg_s.hi, 0.0);
  expect_same(doc.parameters, trainers::read_trainer(trainers::to_json(doc)).parameters);
}

// --- Bad parameter sets name the member ------------------------------------------------------

TEST(TrainerJson, RangeWithLoAboveHiNamesItsPath) {
  const auto e = trainer_error([](boost::json::object& o) {
    at(o, {"erect_spin", "theta_deg"})["period_s"] = boost::json::array{3.0, 2.0};
  });
  EXPECT_EQ(e.field(), "erect_spin.theta_deg.period_s");
  EXPECT_NE(std::string(e.what()).find("lo is above hi"), std::string::npos) << e.what();
}

TEST(TrainerJson, RuleWithTurnsAndSecondsNamesTheRule) {
  const auto e = trainer_error([](boost::json::object& o) { rule(o, 1)["seconds"] = boost::json::array{3.0, 4.0}; });
  EXPECT_EQ(e.field(), "erect_spin.recovery[1]");
  EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
}

TEST(TrainerJson, RuleThatRecoversWithNeitherNamesTheRule) {
  const auto e = trainer_error([](boost::json::object& o) { rule(o, 2).erase("turns"); });
  EXPECT_EQ(e.field(), "erect_spin.recovery[2]");
}

TEST(TrainerJson, RuleThatContinuesWithTurnsNamesTheRule) {
  const auto e = trainer_error([](boost::json::object& o) { rule(o, 4)["turns"] = 2.0; });
  EXPECT_EQ(e.field(), "erect_spin.recovery[4]");
}

TEST(TrainerJson, UnknownMembersAreNamedWhereverTheyAre) {
  EXPECT_EQ(trainer_error([](boost::json::object& o) { o["bogus"] = 1; }).field(), "bogus");
  EXPECT_EQ(trainer_error([](boost::json::object& o) {
              at(o, {"erect_spin", "theta_deg"})["bogus"] = 1;
            }).field(),
            "erect_spin.theta_deg.bogus");
  EXPECT_EQ(trainer_error([](boost::json::object& o) {
              at(o, {"normal_flight", "model"})["bogus"] = 1;
            }).field(),
            "normal_flight.model.bogus");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { rule(o, 0)["bogus"] = 1; }).field(),
            "erect_spin.recovery[0].bogus");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { at(o, {"entry"})["bogus"] = 1; }).field(), "entry.bogus");
}

TEST(TrainerJson, MalformedMembersAreNamed) {
  EXPECT_EQ(trainer_error([](boost::json::object& o) {
              at(o, {"erect_spin"})["roll_s"] = boost::json::array{1.0, 2.0, 3.0};
            }).field(),
            "erect_spin.roll_s");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { at(o, {"erect_spin"})["roll_s"] = "five"; }).field(),
            "erect_spin.roll_s");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { at(o, {"erect_spin"}).erase("seconds_per_turn"); }).field(),
            "erect_spin.seconds_per_turn");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { rule(o, 0)["rudder"] = "sideways"; }).field(),
            "erect_spin.recovery[0].rudder");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { rule(o, 0)["effect"] = "maybe"; }).field(),
            "erect_spin.recovery[0].effect");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { at(o, {"normal_flight"})["kind"] = "glider"; }).field(),
            "normal_flight.kind");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { at(o, {"loading"})["erect_needs_tanks"] = 1; }).field(),
            "loading.erect_needs_tanks");
}

TEST(TrainerJson, ParametersThatCannotBeFlownAreNamed) {
  // entry_s shorter than the roll; a time constant not positive; no mode at all.
  EXPECT_EQ(trainer_error([](boost::json::object& o) { at(o, {"erect_spin"})["entry_s"] = 4.0; }).field(),
            "erect_spin.entry_s");
  EXPECT_EQ(trainer_error([](boost::json::object& o) {
              at(o, {"diving_spiral"})["ias_time_constant_s"] = boost::json::array{0.0, 1.0};
            }).field(),
            "diving_spiral.ias_time_constant_s");
  EXPECT_EQ(trainer_error([](boost::json::object& o) {
              o.erase("erect_spin");
              o.erase("diving_spiral");
            }).field(),
            "erect_spin");
  EXPECT_EQ(
      trainer_error([](boost::json::object& o) { at(o, {"erect_spin"})["recovery"] = boost::json::array{}; }).field(),
      "erect_spin.recovery");
  EXPECT_EQ(trainer_error([](boost::json::object& o) { at(o, {"gearing"})["aileron_max_deg"] = 0.0; }).field(),
            "gearing.aileron_max_deg");
}

// The jet model's coefficients live at normal_flight.model in the JSON form, and the
// error should name them there.

TEST(TrainerJson, JetModelErrorsNameTheirJsonPath) {
  for (const char* key : {"cm_de_per_deg", "cl_max", "cl_alpha_per_deg", "roll_time_constant_s"}) {
    const auto e = trainer_error([key](boost::json::object& o) {
      at(o, {"normal_flight", "model"})[key] = std::string(key) == "cm_de_per_deg" ? 0.01 : 0.0;
    });
    EXPECT_EQ(e.field(), std::string("normal_flight.model.") + key);
  }
}

// --- Cards ------------------------------------------------------------------------------------

TEST(TrainerCardJson, ReadsBothTa4jCardsWithAFlightPerItem) {
  for (const char* file : {"data/cards/ta4j-table-a2.json", "data/cards/ta4j-table-a3.json"}) {
    const boost::json::value v = load_json(file);
    const auto card = trainers::read_trainer_card(v);
    const auto& items = v.at("items").as_array();
    ASSERT_EQ(card.card.items.size(), items.size()) << file;
    ASSERT_EQ(card.item_flights.size(), items.size()) << file;
    for (std::size_t i = 0; i < items.size(); ++i) {
      EXPECT_EQ(card.item_flights[i], items[i].at("flight").as_string()) << file << " item " << i;
      EXPECT_TRUE(card.flights.contains(card.item_flights[i]));
      EXPECT_EQ(card.card.items[i].id, items[i].at("id").as_string());
    }
    EXPECT_EQ(card.flights.size(), v.at("flights").as_object().size());
    for (const auto& [name, spec] : card.flights) {
      const auto& steps = v.at("flights").at(name).at("steps").as_array();
      EXPECT_EQ(spec.steps.size(), steps.size()) << name;
    }
  }
}

json::FieldError card_error(const std::function<void(boost::json::object&)>& edit) {
  static const boost::json::value a2 = load_json("data/cards/ta4j-table-a2.json");
  return error_of(
      edit, [](const boost::json::value& v) { (void)trainers::read_trainer_card(v); }, a2);
}

boost::json::object& item(boost::json::object& o, std::size_t i) { return o.at("items").as_array().at(i).as_object(); }

boost::json::object& step(boost::json::object& o, const char* flight, std::size_t i) {
  return o.at("flights").at(flight).at("steps").as_array().at(i).as_object();
}

TEST(TrainerCardJson, UnknownOrMissingFlightNamesTheItem) {
  const auto e = card_error([](boost::json::object& o) { item(o, 3)["flight"] = "no-such-flight"; });
  EXPECT_EQ(e.field(), "items[3].flight");
  EXPECT_NE(std::string(e.what()).find("no-such-flight"), std::string::npos) << e.what();
  EXPECT_EQ(card_error([](boost::json::object& o) { item(o, 0).erase("flight"); }).field(), "items[0].flight");
  EXPECT_EQ(card_error([](boost::json::object& o) { item(o, 5)["flight"] = 7; }).field(), "items[5].flight");
}

TEST(TrainerCardJson, BadStepsNameTheStep) {
  EXPECT_EQ(card_error([](boost::json::object& o) { step(o, "classic-right", 1)["rudder"] = 1.5; }).field(),
            "flights.classic-right.steps[1].rudder");
  EXPECT_EQ(card_error([](boost::json::object& o) { step(o, "classic-right", 1)["bogus"] = true; }).field(),
            "flights.classic-right.steps[1].bogus");
  EXPECT_EQ(card_error([](boost::json::object& o) {
              step(o, "classic-right", 0)["at"] = boost::json::object{{"t_s", 0}, {"turns", 2}};
            }).field(),
            "flights.classic-right.steps[0].at");
  EXPECT_EQ(card_error([](boost::json::object& o) { step(o, "classic-right", 0)["technique"] = "loop"; }).field(),
            "flights.classic-right.steps[0].technique");
  EXPECT_EQ(card_error([](boost::json::object& o) {
              o.at("flights").at("classic-right").as_object()["loading"] =
                  boost::json::object{{"tanks", false}, {"external_fuel_lb", 1000}};
            }).field(),
            "flights.classic-right.loading.external_fuel_lb");
  EXPECT_EQ(card_error([](boost::json::object& o) { o.erase("flights"); }).field(), "flights");
}

}  // namespace rotary::trainer_json_tests

#undef ROTARY_EXPECT_SAME_DOUBLE

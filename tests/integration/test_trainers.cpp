// Spin trainers (issue 16) through the real rotaryd: the TA-4J parameter set stored
// and read back, refused field by field; Tables A2 and A3 flown for 20 seeds; a
// trainer flight as a simulation (script, or knots of pilot inputs or surfaces) with
// its metrics, history and card; a trainer generated from the GTM's 6-DOF, with its
// residuals, combinations and own card; and all of it still there after a restart.
// One daemon serves the whole suite, and the generation is made once, by the first
// test that needs it.
#include <gtest/gtest.h>

#include "tests/integration/trainer_service_fixture.hpp"

namespace rotary::test::trainer_api {

// 1. Stored by an operator (not an engineer), listed, and read back as given.
TEST_F(TrainerServiceTest, AParameterSetIsStoredByAnOperatorAndReadBackAsGiven) {
  auto eng = client_for("engineer");
  const std::string text = read_text(source_dir() / "data" / "trainers" / "ta4j.json");
  const auto before = trainers_listed();
  expect_field_problem(eng.post_json("/api/v1/trainers", text), 403, "", "an engineer may not store a trainer");
  EXPECT_EQ(trainers_listed(), before) << "the refused one is not stored";

  const auto id = ta4j();
  ASSERT_GT(id, 0);
  EXPECT_EQ(ta4j_location_, "/api/v1/trainers/" + std::to_string(id));
  const auto listed = trainers_listed();
  const auto it = std::find_if(listed.begin(), listed.end(), [&](const auto& t) { return t.at("id") == id; });
  ASSERT_NE(it, listed.end()) << "trainer " << id << " is not listed";
  const auto file = ta4j_parameters();
  EXPECT_EQ(it->at("name"), file.at("name"));
  EXPECT_EQ(it->at("normal_flight"), "jet");
  EXPECT_EQ(it->at("generated"), false);
  EXPECT_TRUE(it->at("aircraft_id").is_null());

  const auto r = eng.get("/api/v1/trainers/" + std::to_string(id));
  ASSERT_EQ(r.status, 200) << r.body;
  const auto shown = json_of(r);
  EXPECT_EQ(shown.at("id"), id);
  EXPECT_TRUE(shown.at("provenance").is_null()) << "a trainer written by hand has no provenance";
  EXPECT_TRUE(shown.at("card").is_null());
  const auto& p = shown.at("parameters");
  // Key members one by one …
  const auto& spt = p.at("erect_spin").at("seconds_per_turn").as_array();
  ASSERT_EQ(spt.size(), 2u);
  EXPECT_EQ(number(spt[0]), number(file.at("erect_spin").at("seconds_per_turn").at(0)));
  EXPECT_EQ(number(spt[1]), number(file.at("erect_spin").at("seconds_per_turn").at(1)));
  EXPECT_EQ(number(p.at("entry").at("aoa_units")), number(file.at("entry").at("aoa_units")));
  EXPECT_EQ(number(p.at("mass_case").at("mass_kg")), number(file.at("mass_case").at("mass_kg")));
  EXPECT_EQ(number(p.at("instruments").at("aoa_units_max")), number(file.at("instruments").at("aoa_units_max")));
  EXPECT_EQ(number(p.at("erect_spin").at("alpha_deg").at("mean").at(0)),
            number(file.at("erect_spin").at("alpha_deg").at("mean").at(0)));
  EXPECT_EQ(p.at("normal_flight").at("kind"), "jet");
  const auto& rules = p.at("erect_spin").at("recovery").as_array();
  ASSERT_EQ(rules.size(), file.at("erect_spin").at("recovery").as_array().size());
  EXPECT_EQ(rules[0].at("name"), file.at("erect_spin").at("recovery").at(0).at("name"));
  EXPECT_EQ(rules[0].at("effect"), "recovers");
  // … and every member the file gives, as it gives it (the stored form adds the defaults).
  std::string why;
  EXPECT_TRUE(holds(file, p, "", why)) << why;
}

// 2. Refused field by field, and nothing stored.
TEST_F(TrainerServiceTest, BadParametersAreRefusedNamingTheMemberAndNothingIsStored) {
  auto ops = client_for("operator");
  const auto before = trainers_listed();
  const auto refused = [&](const std::string& what, const std::string& field, auto change) {
    auto doc = ta4j_parameters();
    change(doc.as_object());
    expect_field_problem(ops.post_json("/api/v1/trainers", boost::json::serialize(doc)), 422, field, what);
  };
  refused("a range with lo above hi", "erect_spin.theta_deg.period_s", [](auto& o) {
    o["erect_spin"].as_object()["theta_deg"].as_object()["period_s"] = {3.0, 2.0};
  });
  refused("an unknown member", "colour", [](auto& o) { o["colour"] = "red"; });
  refused("an unknown member deep down", "erect_spin.theta_deg.phase_deg",
          [](auto& o) { o["erect_spin"].as_object()["theta_deg"].as_object()["phase_deg"] = 0; });
  refused("an unknown normal-flight kind", "normal_flight.kind",
          [](auto& o) { o["normal_flight"].as_object()["kind"] = "x"; });
  refused("a recovery rule with an unknown effect", "erect_spin.recovery[0].effect",
          [](auto& o) { o["erect_spin"].as_object()["recovery"].as_array()[0].as_object()["effect"] = "maybe"; });
  refused("no spin mode at all", "erect_spin", [](auto& o) {
    o.erase("erect_spin");
    o.erase("diving_spiral");
  });
  EXPECT_EQ(trainers_listed(), before) << "a refused parameter set is not stored";
}

// 3. Tables A2 and A3 flown for 20 seeds; a bad card or seed count refused.
TEST_F(TrainerServiceTest, TablesA2AndA3PassForTwentySeeds) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  auto eng = client_for("engineer");
  const std::string target = "/api/v1/trainers/" + std::to_string(id) + "/acceptance";
  for (const std::string table : {"a2", "a3"}) {
    const auto card = table_card(table);
    const auto r = eng.post_json(target, boost::json::serialize(boost::json::object{{"card", card}, {"seeds", 20}}));
    ASSERT_EQ(r.status, 200) << table << ": " << r.body;
    const auto v = json_of(r);
    EXPECT_EQ(v.at("passed"), true) << table << ": " << r.body;
    EXPECT_EQ(v.at("trainer_id"), id);
    EXPECT_EQ(v.at("seeds").as_array().size(), 20u);
    EXPECT_EQ(v.at("flights_flown").as_int64(), static_cast<std::int64_t>(card.at("flights").as_object().size() * 20))
        << "each flight once per seed";
    const auto& items = v.at("items").as_array();
    ASSERT_EQ(items.size(), card.at("items").as_array().size()) << table;
    for (const auto& item : items) {
      EXPECT_EQ(item.at("passed"), true) << table << " item " << item.at("item");
      EXPECT_EQ(item.at("seeds_passed").as_int64(), 20) << table << " item " << item.at("item");
      for (const auto& c : item.at("checks").as_array()) {
        EXPECT_EQ(c.at("seeds_passed").as_int64(), 20)
            << table << " item " << item.at("item") << " " << c.at("quantity") << ": "
            << boost::json::serialize(c.as_object().if_contains("first_failure") ? c.at("first_failure") : nullptr);
      }
    }
  }
  // An item on a flight the card does not have.
  auto card = table_card("a2");
  card.at("items").as_array()[3].as_object()["flight"] = "no-such-flight";
  expect_field_problem(
      eng.post_json(target, boost::json::serialize(boost::json::object{{"card", card}, {"seeds", 20}})), 422,
      "card.items[3].flight", "an item naming a missing flight");
  expect_field_problem(
      eng.post_json(target, boost::json::serialize(boost::json::object{{"card", table_card("a2")}, {"seeds", 101}})),
      422, "seeds", "101 seeds");
  expect_field_problem(eng.post_json("/api/v1/trainers/999999/acceptance",
                                     boost::json::serialize(boost::json::object{{"card", table_card("a2")}})),
                       404, "", "an unknown trainer");
}

// 4. A trainer flight as a simulation: Table A2's classic right spin, seed 3.
TEST_F(TrainerServiceTest, AScriptedTrainerFlightSpinsAsTableA2Says) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  const auto a2 = table_card("a2");
  const auto& spin_check = check_of(item_of(a2, "2"), "seconds_per_turn");
  const double spt_min = number(spin_check.at("min"));
  const double spt_max = number(spin_check.at("max"));
  ASSERT_EQ(spt_min, 3.5);
  ASSERT_EQ(spt_max, 4.0);
  const double turns_max = number(check_of(item_of(a2, "3"), "turns_to_recover").at("max"));
  ASSERT_EQ(turns_max, 1.5);

  auto ops = client_for("operator");
  const auto request = flight_request(id, 3, a2.at("flights").at("classic-right"));
  expect_field_problem(ops.post_json("/api/v1/simulations", boost::json::serialize(request)), 403, "",
                       "an operator may not fly");
  const auto sim = fly(request);
  ASSERT_EQ(sim.at("state"), "completed");
  const auto sim_id = sim.at("id").as_int64();
  EXPECT_EQ(sim.at("trainer_id"), id);
  EXPECT_TRUE(sim.at("aircraft_id").is_null()) << "the TA-4J trainer has no aircraft";
  const auto& m = sim.at("metrics").as_object();
  const auto& t = m.at("trainer").as_object();
  EXPECT_EQ(t.at("mode"), "erect_spin");
  EXPECT_EQ(t.at("side"), "right") << "full right rudder";
  EXPECT_EQ(t.at("trainer_id"), id);
  EXPECT_EQ(t.at("seed").to_number<std::int64_t>(), 3);
  EXPECT_EQ(t.at("uncovered_controls"), false);
  ASSERT_TRUE(t.at("departure_at_s").is_number());
  ASSERT_TRUE(t.at("recovery_at_s").is_number());
  EXPECT_LT(number(t.at("departure_at_s")), number(t.at("recovery_at_s")));
  const auto* developed = phase_of(m, "developed");
  ASSERT_NE(developed, nullptr) << boost::json::serialize(m);
  ASSERT_TRUE(developed->at("seconds_per_turn").is_number());
  const double spt = number(developed->at("seconds_per_turn"));
  EXPECT_GE(spt, spt_min);
  EXPECT_LE(spt, spt_max);
  ASSERT_TRUE(m.at("turns_to_recover").is_number()) << "the classic spin recovers";
  EXPECT_GT(number(m.at("turns_to_recover")), 0.0);
  EXPECT_LE(number(m.at("turns_to_recover")), turns_max);

  // The history: the trainer's five columns, the phase as names.
  auto eng = client_for("engineer");
  const auto h = eng.get("/api/v1/simulations/" + std::to_string(sim_id) + "/history?format=csv");
  ASSERT_EQ(h.status, 200) << h.body;
  EXPECT_EQ(h.header("content-type").value_or(""), "text/csv; charset=utf-8");
  const auto csv = parse_csv(h.body);
  for (const char* c : {"phase", "aoa_units", "ias_kt", "altitude_ft", "turn_needle"}) {
    EXPECT_NE(std::find(csv.columns.begin(), csv.columns.end(), c), csv.columns.end()) << "no column " << c;
  }
  ASSERT_EQ(static_cast<std::int64_t>(csv.rows.size()), sim.at("rows").as_int64());
  const auto phase = csv.column("phase");
  const auto aoa = csv.column("aoa_units");
  const auto needle = csv.column("turn_needle");
  const auto h_ft = csv.column("altitude_ft");
  const auto h_m = csv.column("altitude_m");
  const double aoa_max = number(ta4j_parameters().at("instruments").at("aoa_units_max"));
  const std::set<std::string> known{"normal", "gyration", "entry", "developed", "recovery"};
  std::set<std::string> seen;
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.columns.size());
    seen.insert(row[phase]);
    EXPECT_TRUE(known.contains(row[phase])) << "phase '" << row[phase] << "'";
    const double units = std::stod(row[aoa]);
    EXPECT_GE(units, 0.0);
    EXPECT_LE(units, aoa_max) << "the AOA indicator pegs at its maximum";
    if (row[phase] == "developed") {
      EXPECT_EQ(units, aoa_max) << "pegged at 30 units in the developed spin";
    }
    EXPECT_LE(std::abs(std::stod(row[needle])), 1.0);
    EXPECT_NEAR(std::stod(row[h_ft]) * 0.3048, std::stod(row[h_m]), 1e-6);
  }
  for (const char* p : {"normal", "entry", "developed", "recovery"}) EXPECT_TRUE(seen.contains(p)) << "no " << p;

  // A plain spin test card against the flight.
  const boost::json::object card{
      {"name", "TA-4J developed spin"},
      {"items",
       {{{"test_item", "seconds per turn (Table A2 item 2)"},
         {"phase", "developed"},
         {"checks", {{{"quantity", "seconds_per_turn"}, {"min", spt_min}, {"max", spt_max}}}}}}}};
  const auto c = eng.post_json("/api/v1/simulations/" + std::to_string(sim_id) + "/card", boost::json::serialize(card));
  ASSERT_EQ(c.status, 200) << c.body;
  const auto result = json_of(c);
  EXPECT_EQ(result.at("passed"), true) << c.body;
  EXPECT_NEAR(number(result.at("items").at(0).at("checks").at(0).at("measured")), spt, 1e-9)
      << "the card measures what the metrics say";
}

// 4. The same flight as knots in time: of surface deflections (the 6-DOF's form) and
// of pilot inputs; a knot that gives both is refused.
TEST_F(TrainerServiceTest, ATrainerFlightMayBeGivenAsKnots) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  const auto flight = table_card("a2").at("flights").at("classic-right");
  const auto k = knots_of(id, flight);
  ASSERT_GT(k.surfaces.size(), 100u);

  // Surfaces: accepted and flown.
  const auto by_surfaces = fly(k.request(id, flight, k.surfaces));
  ASSERT_EQ(by_surfaces.at("state"), "completed");
  EXPECT_EQ(by_surfaces.at("trainer_id"), id);
  EXPECT_GT(by_surfaces.at("rows").as_int64(), 100);
  EXPECT_TRUE(by_surfaces.at("metrics").at("trainer").is_object());

  // Pilot inputs with the script's trim: the same spin as the script's.
  const auto by_pilot = fly(k.request(id, flight, k.pilot));
  ASSERT_EQ(by_pilot.at("state"), "completed");
  const auto& m = by_pilot.at("metrics").as_object();
  EXPECT_EQ(m.at("trainer").at("mode"), "erect_spin");
  const auto* developed = phase_of(m, "developed");
  ASSERT_NE(developed, nullptr) << boost::json::serialize(m);
  ASSERT_TRUE(developed->at("seconds_per_turn").is_number());
  EXPECT_GE(number(developed->at("seconds_per_turn")), 3.5);
  EXPECT_LE(number(developed->at("seconds_per_turn")), 4.0);
  ASSERT_TRUE(m.at("turns_to_recover").is_number());
  EXPECT_LE(number(m.at("turns_to_recover")), 1.5);

  // A knot with a surface and a pilot input: refused, naming the knot; nothing queued.
  auto eng = client_for("engineer");
  const auto stored = simulations_stored();
  boost::json::array both = k.surfaces;
  both[1].as_object()["stick_longitudinal"] = 0.2;
  expect_field_problem(eng.post_json("/api/v1/simulations", boost::json::serialize(k.request(id, flight, both))), 422,
                       "controls[1]", "de_deg and stick_longitudinal in one knot");
  EXPECT_EQ(simulations_stored(), stored);
}

// 4. Knots of surfaces are flown as given: where a knot's value is held (the knots
// before and after it the same), the history's surfaces are the knot's.
TEST_F(TrainerServiceTest, KnotsOfSurfacesAreFlownAsGivenWhereTheyAreHeld) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  const auto flight = table_card("a2").at("flights").at("classic-right");
  const auto k = knots_of(id, flight);
  const auto by_surfaces = fly(k.request(id, flight, k.surfaces));
  ASSERT_EQ(by_surfaces.at("state"), "completed");
  auto eng = client_for("engineer");
  const auto flown = parse_csv(
      eng.get("/api/v1/simulations/" + std::to_string(by_surfaces.at("id").as_int64()) + "/history?format=csv").body);
  ASSERT_EQ(static_cast<std::int64_t>(flown.rows.size()), by_surfaces.at("rows").as_int64());
  const auto t_col = flown.column("t_s");
  std::size_t compared = 0;
  for (std::size_t i = 1; i + 1 < k.surfaces.size(); ++i) {
    const auto held = [&](const char* key) {
      return number(k.surfaces[i - 1].at(key)) == number(k.surfaces[i].at(key)) &&
             number(k.surfaces[i + 1].at(key)) == number(k.surfaces[i].at(key));
    };
    if (!held("de_deg") || !held("da_deg") || !held("dr_deg")) continue;
    const double t = number(k.surfaces[i].at("t_s"));
    const auto row = std::find_if(flown.rows.begin(), flown.rows.end(),
                                  [&](const auto& r) { return std::abs(std::stod(r[t_col]) - t) < 1e-6; });
    if (row == flown.rows.end()) continue;
    for (const char* surface : {"de_deg", "da_deg", "dr_deg"}) {
      EXPECT_NEAR(std::stod((*row)[flown.column(surface)]), number(k.surfaces[i].at(surface)), 1e-6)
          << surface << " at t " << t;
    }
    ++compared;
  }
  EXPECT_GE(compared, 10u) << "the pro-spin controls are held for many knots";
}

// 6. After a restart on the same data directory the trainers are there and fly the
// same flights.
TEST_F(TrainerServiceTest, TrainersSurviveARestartAndStillFly) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  const auto flight = table_card("a2").at("flights").at("classic-right");
  const auto before = fly(flight_request(id, 3, flight));
  ASSERT_EQ(before.at("state"), "completed");
  const auto listed = trainers_listed();
  const auto shown = json_of(client_for("engineer").get("/api/v1/trainers/" + std::to_string(id)));

  daemon_->signal(SIGTERM);
  ASSERT_EQ(daemon_->wait(), 0) << daemon_->output();
  daemon_->start();

  EXPECT_EQ(trainers_listed(), listed);
  EXPECT_EQ(json_of(client_for("engineer").get("/api/v1/trainers/" + std::to_string(id))), shown);
  const auto after = fly(flight_request(id, 3, flight));
  ASSERT_EQ(after.at("state"), "completed");
  EXPECT_EQ(after.at("metrics").at("trainer").at("mode"), "erect_spin");
  EXPECT_EQ(after.at("metrics"), before.at("metrics")) << "the same seed and controls give the same flight";
}

}  // namespace rotary::test::trainer_api

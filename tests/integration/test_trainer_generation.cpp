// A spin trainer generated from the GTM's own data through the 6-DOF (issue 16),
// through the real rotaryd: the job, the residuals against the 6-DOF, the
// combinations the data cover, the trainer's own card, and a bad request.
#include <gtest/gtest.h>

#include "tests/integration/trainer_service_fixture.hpp"

namespace rotary::test::trainer_api {

// 5. A trainer generated from the GTM T2's 6-DOF reproduces it.
TEST_F(TrainerServiceTest, ATrainerGeneratedFromTheGtmSixDofReproducesIt) {
  const auto& g = generated();
  ASSERT_GT(g.trainer, 0) << g.error;
  EXPECT_EQ(g.location, "/api/v1/trainer-jobs/" + std::to_string(g.job));
  EXPECT_LT(g.seconds, 120.0);
  EXPECT_EQ(g.job_json.at("aircraft_id"), g.aircraft);
  EXPECT_TRUE(g.job_json.at("error").is_null());

  auto eng = client_for("engineer");
  const auto r = eng.get("/api/v1/trainers/" + std::to_string(g.trainer));
  ASSERT_EQ(r.status, 200) << r.body;
  const auto v = json_of(r);
  EXPECT_EQ(v.at("normal_flight"), "sixdof");
  EXPECT_EQ(v.at("generated"), true);
  EXPECT_EQ(v.at("aircraft_id"), g.aircraft);
  const auto& p = v.at("parameters");
  EXPECT_EQ(p.at("normal_flight").at("kind"), "sixdof");
  EXPECT_EQ(p.at("normal_flight").at("aircraft_id"), g.aircraft);

  const auto& prov = v.at("provenance");
  ASSERT_TRUE(prov.is_object()) << r.body;
  EXPECT_EQ(prov.at("reproduces"), true) << boost::json::serialize(prov.at("residuals"));
  EXPECT_EQ(prov.at("acceptance").at("passed"), true) << boost::json::serialize(prov.at("acceptance"));
  // Every residual within, by its own figures against the issue's tolerances.
  std::set<std::string> spin_quantities;
  std::set<std::string> recovered_flights;
  for (const auto& x : prov.at("residuals").as_array()) {
    const std::string what = boost::json::serialize(x);
    EXPECT_EQ(x.at("within"), true) << what;
    const auto& q = x.at("quantity").as_string();
    if (x.at("flight") == "spin") spin_quantities.emplace(q);
    if (q == "recovered" || q == "beyond_data") continue;
    ASSERT_TRUE(x.at("sixdof").is_number() && x.at("trainer").is_number()) << what;
    const double six = number(x.at("sixdof"));
    const double tr = number(x.at("trainer"));
    if (q == "seconds_per_turn") {
      EXPECT_EQ(x.at("relative"), true) << what;
      EXPECT_LE(std::abs(tr - six) / six, 0.10) << what;
    } else if (q == "alpha_mean_deg") {
      EXPECT_LE(std::abs(tr - six), 3.0) << what;
    } else if (q == "theta_mean_deg") {
      EXPECT_LE(std::abs(tr - six), 5.0) << what;
    } else if (q == "turns_to_recover") {
      EXPECT_LE(std::abs(tr - six), 0.5) << what;
      recovered_flights.emplace(x.at("flight").as_string());
    } else {
      ADD_FAILURE() << "a residual of an unknown quantity: " << what;
    }
  }
  EXPECT_EQ(spin_quantities, (std::set<std::string>{"seconds_per_turn", "alpha_mean_deg", "theta_mean_deg"}));
  EXPECT_FALSE(recovered_flights.empty()) << "some combination recovers on the GTM";

  // Every combination of the plan, with its senses relative to the spin and an effect.
  struct Combination {
    const char* name;
    const char* rudder;
    const char* lateral;
    const char* longitudinal;
  };
  const Combination plan[] = {{"recovery controls", "against", "neutral", "forward"},
                              {"all neutral", "neutral", "neutral", "neutral"},
                              {"rudder only", "against", "neutral", "neutral"},
                              {"elevator only", "neutral", "neutral", "forward"},
                              {"aileron with the spin", "neutral", "with", "neutral"},
                              {"aileron against the spin", "neutral", "against", "neutral"}};
  const auto& rules = p.at("erect_spin").at("recovery").as_array();
  const auto& sims = prov.at("simulations").as_object();
  for (const auto& k : plan) {
    const auto rule = std::find_if(rules.begin(), rules.end(), [&](const auto& x) { return x.at("name") == k.name; });
    ASSERT_NE(rule, rules.end()) << "no rule for " << k.name;
    EXPECT_EQ(rule->at("rudder"), k.rudder) << k.name;
    EXPECT_EQ(rule->at("lateral"), k.lateral) << k.name;
    EXPECT_EQ(rule->at("longitudinal"), k.longitudinal) << k.name;
    const auto& effect = rule->at("effect").as_string();
    EXPECT_TRUE(effect == "recovers" || effect == "continues" || effect == "not_covered") << k.name << ": " << effect;
    EXPECT_EQ(effect == "recovers", rule->as_object().contains("turns")) << k.name;
    EXPECT_EQ(effect == "recovers", recovered_flights.contains(k.name))
        << k.name << ": a recovering rule is the one whose 6-DOF flight recovered";
    EXPECT_TRUE(sims.contains(k.name)) << k.name << ": the GTM database covers every combination, each is flown";
  }
  // Each of its flights is a stored, completed 6-DOF simulation of the aircraft.
  EXPECT_EQ(sims.size(), 7u) << "the spin and six recoveries";
  EXPECT_EQ(g.job_json.at("simulations"), prov.at("simulations"));
  for (const auto& kv : sims) {
    const auto s = eng.get("/api/v1/simulations/" + std::to_string(kv.value().as_int64()));
    ASSERT_EQ(s.status, 200) << kv.key();
    const auto sv = json_of(s);
    EXPECT_EQ(sv.at("state"), "completed") << kv.key();
    EXPECT_EQ(sv.at("aircraft_id"), g.aircraft) << kv.key();
  }
}

// 5. … and passes the card written for it from its 6-DOF flights, for 20 seeds.
TEST_F(TrainerServiceTest, AGeneratedTrainerPassesItsOwnCardForTwentySeeds) {
  const auto& g = generated();
  ASSERT_GT(g.trainer, 0) << g.error;
  auto eng = client_for("engineer");
  const auto r = eng.post_json("/api/v1/trainers/" + std::to_string(g.trainer) + "/acceptance",
                               R"({"card": "generated", "seeds": 20})");
  ASSERT_EQ(r.status, 200) << r.body;
  const auto v = json_of(r);
  EXPECT_EQ(v.at("passed"), true) << r.body;
  EXPECT_EQ(v.at("seeds").as_array().size(), 20u);
  ASSERT_FALSE(v.at("items").as_array().empty());
  for (const auto& item : v.at("items").as_array()) {
    EXPECT_EQ(item.at("seeds_passed").as_int64(), 20) << boost::json::serialize(item);
  }
  // A trainer written by hand has no card of its own.
  const auto ta = ta4j();
  ASSERT_GT(ta, 0);
  expect_field_problem(
      eng.post_json("/api/v1/trainers/" + std::to_string(ta) + "/acceptance", R"({"card": "generated"})"), 422, "card",
      "the TA-4J has no generated card");
}

// 5. A bad generation request is refused before anything is queued.
TEST_F(TrainerServiceTest, ABadGenerationRequestIsRefused) {
  const auto aircraft = gtm_aircraft();
  ASSERT_GT(aircraft, 0);
  auto eng = client_for("engineer");
  const std::string target = "/api/v1/aircraft/" + std::to_string(aircraft) + "/trainer";
  const auto stored = simulations_stored();
  expect_field_problem(eng.post_json(target, R"({"direction": "up"})"), 422, "direction", "direction up");
  expect_field_problem(eng.post_json("/api/v1/aircraft/999999/trainer", "{}"), 404, "", "an unknown aircraft");
  auto ops = client_for("operator");
  expect_field_problem(ops.post_json(target, "{}"), 403, "", "an operator may not generate");
  EXPECT_EQ(simulations_stored(), stored) << "no 6-DOF flight was queued";
}

}  // namespace rotary::test::trainer_api

// Forced-oscillation tables through the router, and 6-DOF simulations flown on
// aerodynamics built from the aircraft's stored rotary-balance datasets.
#include <chrono>
#include <thread>

#include "tests/unit/api/api_fixture.hpp"

using namespace rotary;
using rotary::test::ApiFixture;

namespace {

class OscillationRoutes : public ApiFixture {
 protected:
  std::int64_t aircraft_ = 0;
  void SetUp() override { aircraft_ = create_gtm(); }
  std::string base() const { return "/api/v1/aircraft/" + std::to_string(aircraft_); }
  std::int64_t import_dataset(const std::string& csv) { return import_csv(aircraft_, csv); }
  std::int64_t import_gtm_dataset(const char* table) {
    return import_dataset(test::read_text(test::gtm_dir() / table));
  }
  std::int64_t import_table(const char* file, std::optional<store::Role> role = store::Role::engineer) {
    const auto r = call(
        {api::Method::post, base() + "/oscillation-tables", role, test::read_text(test::gtm_dir() / file), "text/csv"});
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).at("id").as_int64();
  }
  static std::string ids(const std::vector<std::int64_t>& v) {
    std::string s = "[";
    for (const auto id : v) s += (s.size() > 1 ? "," : "") + std::to_string(id);
    return s + "]";
  }
};

const std::string header = "config,alpha_deg,beta_deg,omega_b_2v,de_deg,da_deg,dr_deg,CX,CY,CZ,Cl,Cm,Cn\n";

}  // namespace

TEST_F(OscillationRoutes, TablesAreImportedCheckedAndReadBack) {
  const auto id = import_table("osc_pitch_rate_increment.csv");
  const auto rec = json_of(get("/api/v1/oscillation-tables/" + std::to_string(id)));
  EXPECT_EQ(rec.at("name").as_string(), "pitch");  // named after its rate by default
  EXPECT_EQ(rec.at("rate").as_string(), "q_hat");
  EXPECT_EQ(rec.at("outputs"), boost::json::parse(R"(["dCX","dCZ","dCm"])"));
  EXPECT_GT(rec.at("alpha_count").as_int64(), 10);
  const auto csv = get("/api/v1/oscillation-tables/" + std::to_string(id) + "?format=csv");
  EXPECT_EQ(csv.status, 200);
  EXPECT_EQ(csv.body, test::read_text(test::gtm_dir() / "osc_pitch_rate_increment.csv"));
  import_table("osc_roll_rate_increment.csv", store::Role::operator_);

  // The same name again: a conflict naming the table that has it.
  const auto again = call({api::Method::post, base() + "/oscillation-tables", store::Role::engineer,
                           test::read_text(test::gtm_dir() / "osc_pitch_rate_increment.csv"), "text/csv"});
  expect_problem(again, 409);
  EXPECT_EQ(json_of(again).at("id").as_int64(), id);

  const auto fault = [&](const std::string& body) {
    const auto r =
        call({api::Method::post, base() + "/oscillation-tables?name=bad", store::Role::engineer, body, "text/csv"});
    expect_problem(r, 422);
    return json_of(r);
  };
  const auto wrong_rate = fault("alpha_deg,x_hat,dCm\n0,0,0\n");
  EXPECT_EQ(wrong_rate.at("line").as_int64(), 1);
  EXPECT_EQ(wrong_rate.at("column").as_int64(), 2);
  const auto not_a_number = fault("alpha_deg,q_hat,dCm\n0,-0.01,0.1\n0,0.01,x\n");
  EXPECT_EQ(not_a_number.at("line").as_int64(), 3);
  EXPECT_EQ(not_a_number.at("column").as_int64(), 3);
  const auto missing = fault("alpha_deg,q_hat,dCm\n0,-0.01,0.1\n0,0.01,0.2\n10,0.01,0.3\n");
  EXPECT_NE(std::string(missing.at("detail").as_string()).find("do not fill"), std::string::npos) << missing;
  expect_problem(call({api::Method::post, "/api/v1/aircraft/99/oscillation-tables", store::Role::engineer,
                       "alpha_deg,q_hat,dCm\n0,-0.01,0.1\n0,0.01,0.2\n", "text/csv"}),
                 404);
  // Nothing was stored by the failures.
  const auto listed = json_of(get(base() + "/oscillation-tables"));
  EXPECT_EQ(listed.at("oscillation_tables").as_array().size(), 2u);
  expect_problem(get("/api/v1/oscillation-tables/99"), 404);
}

// GTM's four rotary-balance tables as stored datasets plus its three forced-
// oscillation tables imported: the 6-DOF on them keeps the pro-spin right spin it
// was started on, as it does on GTM's database (the analysis test compares the two
// closely; here the point is the path from stored data to a flown spin).
TEST_F(OscillationRoutes, ASpinIsFlownOnTheStoredDatasets) {
  const std::vector<std::int64_t> datasets = {
      import_gtm_dataset("rb_neutral.csv"), import_gtm_dataset("rb_prospin_right.csv"),
      import_gtm_dataset("rb_recovery_right.csv"), import_gtm_dataset("rb_rudder_right.csv")};
  const std::vector<std::int64_t> tables = {import_table("osc_roll_rate_increment.csv"),
                                            import_table("osc_pitch_rate_increment.csv"),
                                            import_table("osc_yaw_rate_increment.csv")};
  const std::string request = R"({"aircraft_id":)" + std::to_string(aircraft_) +
                              R"(,"initial":{"kind":"mode","dataset_id":)" + std::to_string(datasets[1]) +
                              R"(},"duration_s":12,"aero":{"model":"datasets","dataset_ids":)" + ids(datasets) +
                              R"(,"oscillation_table_ids":)" + ids(tables) + "}}";
  const auto r = post_json("/api/v1/simulations", request, store::Role::engineer);
  ASSERT_EQ(r.status, 202) << r.body;
  // The same with the configuration named instead of its datasets. (Without the
  // forced-oscillation tables there is no damping beyond the rotary data's, and the
  // GTM leaves this spin within 3 s and tumbles — on its database as on the datasets.)
  const auto cfg = json_of(get("/api/v1/datasets/" + std::to_string(datasets[0]))).at("configuration_id").as_int64();
  const std::string by_config = R"({"aircraft_id":)" + std::to_string(aircraft_) +
                                R"(,"initial":{"kind":"mode","dataset_id":)" + std::to_string(datasets[1]) +
                                R"(},"duration_s":12,"aero":{"model":"datasets","configuration_id":)" +
                                std::to_string(cfg) + R"(,"oscillation_table_ids":)" + ids(tables) + "}}";
  const auto r2 = post_json("/api/v1/simulations", by_config, store::Role::engineer);
  ASSERT_EQ(r2.status, 202) << r2.body;
  // And on the datasets alone: that the request's aero is what is flown shows in the
  // tumble, which the default (GTM's database with its dynamic derivatives) does not do.
  const std::string undamped = R"({"aircraft_id":)" + std::to_string(aircraft_) +
                               R"(,"initial":{"kind":"mode","dataset_id":)" + std::to_string(datasets[1]) +
                               R"(},"duration_s":12,"aero":{"model":"datasets","dataset_ids":)" + ids(datasets) + "}}";
  const auto r3 = post_json("/api/v1/simulations", undamped, store::Role::engineer);
  ASSERT_EQ(r3.status, 202) << r3.body;
  simulations_.start();
  for (const auto& response : {r, r2}) {
    const auto done = wait_simulation(json_of(response).at("id").as_int64());
    ASSERT_EQ(done.at("state").as_string(), "completed") << done;
    const auto& metrics = done.at("metrics");
    EXPECT_NE(metrics.at("kind").as_string(), "none") << response.body;
    const auto& phase = metrics.at("phases").at(metrics.at("phases").as_array().size() - 1);
    EXPECT_GT(phase.at("turns").as_double(), 2.0) << metrics;  // 12 s of a ~1.8 s/turn right spin
    EXPECT_GT(phase.at("alpha_deg").at("mean").as_double(), 25.0) << metrics;
  }
  const auto tumbled = wait_simulation(json_of(r3).at("id").as_int64());
  ASSERT_EQ(tumbled.at("state").as_string(), "completed") << tumbled;
  const auto& alpha = tumbled.at("metrics").at("phases").at(0).at("alpha_deg");
  EXPECT_GT(alpha.at("max").as_double() - alpha.at("min").as_double(), 180.0) << tumbled;  // past ±90°
}

TEST_F(OscillationRoutes, BadAeroNamesTheMemberAndWhy) {
  const auto neutral = import_gtm_dataset("rb_neutral.csv");
  const auto prospin = import_gtm_dataset("rb_prospin_right.csv");
  const auto roll = import_table("osc_roll_rate_increment.csv");
  const auto roll_too_response =
      call({api::Method::post, base() + "/oscillation-tables?name=roll2", store::Role::engineer,
            test::read_text(test::gtm_dir() / "osc_roll_rate_increment.csv"), "text/csv"});
  ASSERT_EQ(roll_too_response.status, 201) << roll_too_response.body;
  const auto roll_too = json_of(roll_too_response).at("id").as_int64();
  // A partial grid: α 0 at β −45 has Ω̄ −0.5 and −0.3, β 0 only −0.5.
  const auto partial = import_dataset(header +
                                      "partial,0,-45,-0.5,0,0,0,0.01,0.8,-0.28,0.07,-1.7,-0.11\n"
                                      "partial,0,-45,-0.3,0,0,0,0.04,0.8,-0.10,0.09,-1.0,-0.08\n"
                                      "partial,0,0,-0.5,0,0,0,0.04,0.0,-0.10,0.00,-1.0,0.00\n");
  // Another aircraft's dataset.
  const auto other_aircraft =
      json_of(post_json("/api/v1/aircraft", test::read_text(test::gtm_dir() / "aircraft.json"), store::Role::operator_))
          .at("id")
          .as_int64();
  const auto foreign = json_of(post_csv("/api/v1/aircraft/" + std::to_string(other_aircraft) + "/import",
                                        test::read_text(test::gtm_dir() / "rb_neutral.csv")))
                           .at("datasets")
                           .at(0)
                           .at("id")
                           .as_int64();

  const std::string head =
      R"({"aircraft_id":)" + std::to_string(aircraft_) + R"(,"initial":{"kind":"trim","velocity_m_s":40},"aero":)";
  const auto problem = [&](const std::string& aero) {
    const auto r = post_json("/api/v1/simulations", head + aero + "}", store::Role::engineer);
    expect_problem(r, 422);
    return json_of(r);
  };
  const auto field = [&](const std::string& aero) { return std::string(problem(aero).at("field").as_string()); };
  EXPECT_EQ(field(R"({"model":"datasets"})"), "aero.dataset_ids");
  EXPECT_EQ(field(R"({"model":"datasets","dataset_ids":[1],"configuration_id":1})"), "aero.dataset_ids");
  EXPECT_EQ(
      field(R"({"model":"datasets","dataset_ids":[)" + std::to_string(neutral) + "," + std::to_string(foreign) + "]}"),
      "aero.dataset_ids[1]");
  EXPECT_EQ(field(R"({"model":"datasets","dataset_ids":[)" + std::to_string(neutral) + ",0.5]}"),
            "aero.dataset_ids[1]");
  EXPECT_EQ(
      field(R"({"model":"datasets","dataset_ids":[)" + std::to_string(neutral) + "," + std::to_string(partial) + "]}"),
      "aero.dataset_ids[1]");  // of another configuration ("partial")
  EXPECT_EQ(field(R"({"model":"datasets","dataset_ids":[)" + std::to_string(neutral) +
                  R"(],"oscillation_table_ids":[)" + std::to_string(roll) + "," + std::to_string(roll_too) + "]}"),
            "aero.oscillation_table_ids[1]");
  EXPECT_EQ(
      field(R"({"model":"datasets","dataset_ids":[)" + std::to_string(prospin) + R"(],"oscillation_offsets":"some"})"),
      "aero.oscillation_offsets");
  const auto incomplete = problem(R"({"model":"datasets","dataset_ids":[)" + std::to_string(partial) + "]}");
  EXPECT_EQ(incomplete.at("field").as_string(), "aero");
  const std::string detail(incomplete.at("detail").as_string());
  EXPECT_NE(detail.find("has no point at α 0°, β 0°, Ω̄ -0.3"), std::string::npos) << detail;
}

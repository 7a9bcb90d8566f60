#include <cmath>

#include "analysis/aircraft/coefficient_table.hpp"
#include "tests/unit/api/api_fixture.hpp"

using namespace rotary;
using api::Method;
using store::Role;

namespace {

class Handlers : public test::ApiFixture {};

std::string aircraft_with(const std::string& reference, const std::string& extra = "") {
  return R"({"name": "test", "reference": )" + reference + extra + "}";
}

const std::string good_reference = R"({"span_m": 2.0, "area_m2": 0.5, "chord_m": 0.28, "mrc_x_frac_chord": 0.25})";

std::int64_t stored_points(store::Store& s) {
  return s.read([](store::Connection& c) {
    auto& st = c.cached("SELECT count(*) FROM test_point");
    return st.step() ? st.get_int64(0) : -1;
  });
}

}  // namespace

TEST_F(Handlers, HealthNeedsNoTokenAndReportsVersions) {
  const auto r = get("/api/v1/health", std::nullopt);
  ASSERT_EQ(r.status, 200);
  const auto v = json_of(r);
  EXPECT_EQ(v.at("status").as_string(), "ok");
  EXPECT_EQ(v.at("version").as_string(), "test");
  EXPECT_EQ(v.at("schema_version").as_int64(), store_.schema_version());
}

TEST_F(Handlers, AircraftRoundTripWithMassCasesAndConfigurations) {
  const auto id = create_gtm();
  const auto r = get("/api/v1/aircraft/" + std::to_string(id), Role::engineer);
  ASSERT_EQ(r.status, 200);
  const auto v = json_of(r);
  EXPECT_EQ(v.at("reference").at("span_m").as_double(), 2.08751424);
  ASSERT_EQ(v.at("mass_cases").as_array().size(), 1u);
  EXPECT_EQ(v.at("mass_cases").at(0).at("cg_x_frac_chord").as_double(), 0.2199);
  EXPECT_TRUE(v.at("configurations").as_array().empty());

  const auto cfg =
      post_json("/api/v1/aircraft/" + std::to_string(id) + "/configurations", R"({"name": "BWHV"})", Role::operator_);
  ASSERT_EQ(cfg.status, 201) << cfg.body;
  const auto cfg_id = json_of(cfg).at("id").as_int64();
  const auto got = json_of(get("/api/v1/configurations/" + std::to_string(cfg_id)));
  EXPECT_EQ(got.at("components"), (boost::json::array{"B", "W", "H", "V"}));
  expect_problem(
      post_json("/api/v1/aircraft/" + std::to_string(id) + "/configurations", R"({"name": "BWHV"})", Role::operator_),
      409);
  const auto list = json_of(get("/api/v1/aircraft"));
  EXPECT_EQ(list.at("aircraft").as_array().size(), 1u);
}

TEST_F(Handlers, MassCaseLifecycle) {
  const auto id = create_gtm();
  const std::string mc =
      R"({"name": "light", "mass_kg": 20, "ixx_kg_m2": 1.5, "iyy_kg_m2": 6, "izz_kg_m2": 7, "cg_x_frac_chord": 0.3, "altitude_m": 0})";
  const auto created = post_json("/api/v1/aircraft/" + std::to_string(id) + "/mass-cases", mc, Role::engineer);
  ASSERT_EQ(created.status, 201) << created.body;
  const auto mid = std::to_string(json_of(created).at("id").as_int64());
  EXPECT_EQ(json_of(get("/api/v1/mass-cases/" + mid)).at("ixz_kg_m2").as_double(), 0.0);  // optional, 0
  std::string heavier = mc;
  heavier.replace(heavier.find("20"), 2, "22");
  const auto put = call({Method::put, "/api/v1/mass-cases/" + mid, Role::engineer, heavier, "application/json"});
  ASSERT_EQ(put.status, 200) << put.body;
  EXPECT_EQ(json_of(put).at("mass_kg").as_double(), 22.0);
  EXPECT_EQ(call({Method::delete_, "/api/v1/mass-cases/" + mid, Role::engineer, "", "", false}).status, 204);
  expect_problem(get("/api/v1/mass-cases/" + mid), 404);
  expect_problem(post_json("/api/v1/aircraft/999/mass-cases", mc, Role::engineer), 404);
}

TEST_F(Handlers, BadAircraftValuesAre422NamingTheField) {
  struct Case {
    std::string body;
    std::string field;
  };
  const std::vector<Case> cases = {
      {aircraft_with(R"({"span_m": -2.0, "area_m2": 0.5, "chord_m": 0.28, "mrc_x_frac_chord": 0.25})"),
       "reference.span_m"},
      {aircraft_with(R"({"span_m": 2.0, "area_m2": 0, "chord_m": 0.28, "mrc_x_frac_chord": 0.25})"),
       "reference.area_m2"},
      {aircraft_with(R"({"span_m": 2.0, "area_m2": 0.5, "mrc_x_frac_chord": 0.25})"), "reference.chord_m"},
      {aircraft_with(R"({"span_m": "2", "area_m2": 0.5, "chord_m": 0.28, "mrc_x_frac_chord": 0.25})"),
       "reference.span_m"},
      {aircraft_with(
           good_reference,
           R"(, "mass_cases": [{"name": "m", "mass_kg": 1, "ixx_kg_m2": -1, "iyy_kg_m2": 1, "izz_kg_m2": 1, "cg_x_frac_chord": 0.2, "altitude_m": 0}])"),
       "mass_cases[0].ixx_kg_m2"},
      {aircraft_with(
           good_reference,
           R"(, "mass_cases": [{"name": "m", "mass_kg": -5, "ixx_kg_m2": 1, "iyy_kg_m2": 1, "izz_kg_m2": 1, "cg_x_frac_chord": 0.2, "altitude_m": 0}])"),
       "mass_cases[0].mass_kg"},
      {aircraft_with(good_reference, R"(, "colour": "red")"), "colour"},
      {R"({"reference": )" + good_reference + "}", "name"},
      {"[1, 2]", "body"},
  };
  for (const auto& c : cases) {
    const auto r = post_json("/api/v1/aircraft", c.body, Role::operator_);
    expect_problem(r, 422);
    EXPECT_EQ(json_of(r).at("field").as_string(), c.field) << c.body;
  }
  EXPECT_TRUE(json_of(get("/api/v1/aircraft")).at("aircraft").as_array().empty());
}

TEST_F(Handlers, MalformedJsonIs400WithPosition) {
  const auto r = post_json("/api/v1/aircraft", "{\"name\": \"x\",\n \"reference\": {", Role::operator_);
  expect_problem(r, 400);
  EXPECT_EQ(json_of(r).at("line").as_int64(), 2);
}

TEST_F(Handlers, WrongContentTypeIs415) {
  expect_problem(call({Method::post, "/api/v1/aircraft", Role::operator_, "{}", "text/plain"}), 415);
  expect_problem(call({Method::post, "/api/v1/aircraft/1/import", Role::operator_, "a,b", "application/json"}), 415);
}

TEST_F(Handlers, RoutingErrors) {
  expect_problem(get("/api/v1/nothing"), 404);
  expect_problem(get("/api/v1/aircraft/abc"), 404);
  expect_problem(get("/api/v1/aircraft/-1"), 404);
  expect_problem(get("/api/v1/aircraft/12345"), 404);
  const auto r = call({Method::delete_, "/api/v1/aircraft", Role::admin, "", "", false});
  expect_problem(r, 405);
  bool has_allow = false;
  for (const auto& h : r.headers) has_allow = has_allow || (h.name == "allow" && h.value == "POST, GET");
  EXPECT_TRUE(has_allow);
}

TEST_F(Handlers, AuthErrors) {
  expect_problem(get("/api/v1/aircraft", std::nullopt), 401);
  auto req = make_request({Method::get, "/api/v1/aircraft", std::nullopt, "", "", false});
  req.headers.push_back({"authorization", "Bearer rty_not-a-token"});
  expect_problem(router_.handle(req), 401);
  expect_problem(post_json("/api/v1/aircraft", "{}", Role::engineer), 403);
}

TEST_F(Handlers, BodyFramingAndLimits) {
  expect_problem(call({Method::post, "/api/v1/aircraft", Role::operator_, "", "application/json", false}), 411);
  auto req = make_request({Method::post, "/api/v1/aircraft", Role::operator_, "", "application/json", false});
  req.headers.push_back({"content-length", std::to_string(api::default_body_limit + 1)});
  expect_problem(router_.preflight(req).reject.value(), 413);
  auto import = make_request({Method::post, "/api/v1/aircraft/1/import", Role::operator_, "", "text/csv", false});
  import.headers.push_back({"content-length", std::to_string(api::import_body_limit)});
  EXPECT_FALSE(router_.preflight(import).reject.has_value());
  EXPECT_EQ(router_.preflight(import).body_limit, api::import_body_limit);
}

TEST_F(Handlers, ImportGroupsByControlsAndExportsExactly) {
  const auto id = std::to_string(create_gtm());
  const std::string table = test::read_text(test::gtm_dir() / "rb_neutral.csv");
  const auto r = post_csv("/api/v1/aircraft/" + id + "/import?config=ignored", table);
  ASSERT_EQ(r.status, 201) << r.body;
  const auto v = json_of(r);
  ASSERT_EQ(v.at("datasets").as_array().size(), 1u);
  const auto& ds = v.at("datasets").at(0);
  EXPECT_EQ(ds.at("points").as_int64(), 4347);
  EXPECT_EQ(ds.at("controls").at("dr_deg").as_double(), 0.0);
  // The config column of the table wins over ?config=.
  const auto cfg = json_of(get("/api/v1/configurations/" + std::to_string(v.at("configuration_id").as_int64())));
  EXPECT_EQ(cfg.at("name").as_string(), "complete");

  const auto csv = get("/api/v1/datasets/" + std::to_string(ds.at("id").as_int64()) + "/points?format=csv");
  ASSERT_EQ(csv.status, 200);
  const auto in = analysis::parse_coefficient_table(table);
  const auto out = analysis::parse_coefficient_table(csv.body);
  ASSERT_EQ(out.rows.size(), in.rows.size());
  for (std::size_t i = 0; i < in.rows.size(); ++i) {
    ASSERT_EQ(out.rows[i].point.coefficients.as_array(), in.rows[i].point.coefficients.as_array()) << i;
    ASSERT_EQ(out.rows[i].point.lift_drag.c_drag, in.rows[i].point.lift_drag.c_drag) << i;
    ASSERT_EQ(out.rows[i].point.alpha_deg, in.rows[i].point.alpha_deg) << i;
  }
  const auto json = json_of(get("/api/v1/datasets/" + std::to_string(ds.at("id").as_int64()) + "/points"));
  EXPECT_EQ(json.at("points").as_array().size(), 4347u);
  EXPECT_EQ(json.at("points").at(0).at("Cm").as_double(), -1.74376);
}

TEST_F(Handlers, MixedControlSettingsMakeOneDatasetEach) {
  const auto id = std::to_string(create_gtm());
  const std::string csv =
      "alpha_deg,beta_deg,omega_b_2v,de_deg,dr_deg,CX,CY,CZ,Cl,Cm,Cn\n"
      "10,0,0,0,0,0,0,-0.5,0,0,0\n"
      "10,0,0.1,-20,-30,0,0,-0.5,0,0,0\n"
      "20,0,0,0,0,0,0,-0.8,0,0,0\n";
  const auto r = post_csv("/api/v1/aircraft/" + id + "/import?config=BWHV", csv);
  ASSERT_EQ(r.status, 201) << r.body;
  const auto ds = json_of(r).at("datasets").as_array();
  ASSERT_EQ(ds.size(), 2u);
  EXPECT_EQ(ds[0].at("points").as_int64(), 2);
  EXPECT_EQ(ds[1].at("points").as_int64(), 1);
  EXPECT_EQ(ds[1].at("controls").at("de_deg").as_double(), -20.0);
}

TEST_F(Handlers, ABadRowRejectsTheWholeImport) {
  const auto id = std::to_string(create_gtm());
  std::string table = test::read_text(test::gtm_dir() / "rb_neutral.csv");
  ASSERT_EQ(post_csv("/api/v1/aircraft/" + id + "/import", table).status, 201);
  const auto before = stored_points(store_);
  // Break one row deep inside: line 2001, the 12th field (Cm).
  std::size_t pos = 0;
  for (int line = 1; line < 2001; ++line) pos = table.find('\n', pos) + 1;
  std::size_t field = pos;
  for (int f = 1; f < 12; ++f) field = table.find(',', field) + 1;
  table.replace(field, table.find(',', field) - field, "1.2.3");
  const auto r = post_csv("/api/v1/aircraft/" + id + "/import", table);
  expect_problem(r, 400);
  const auto v = json_of(r);
  EXPECT_EQ(v.at("line").as_int64(), 2001);
  EXPECT_EQ(v.at("column").as_int64(), 12);
  EXPECT_EQ(v.at("field").as_string(), "Cm");
  EXPECT_EQ(stored_points(store_), before);

  const auto value = post_csv("/api/v1/aircraft/" + id + "/import?config=x",
                              "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn\n10,0,3,0,0,0,0,0,0\n");
  expect_problem(value, 422);
  EXPECT_EQ(json_of(value).at("field").as_string(), "omega_b_2v");
  expect_problem(post_csv("/api/v1/aircraft/" + id + "/import",
                          "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn\n10,0,0,0,0,0,0,0,0\n"),
                 422);  // no config column and no ?config=
  expect_problem(post_csv("/api/v1/aircraft/999/import?config=x",
                          "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn\n10,0,0,0,0,0,0,0,0\n"),
                 404);
  EXPECT_EQ(stored_points(store_), before);
}

TEST_F(Handlers, TokensAreCreatedOnceShownAndRevocable) {
  const auto r = post_json("/api/v1/tokens", R"({"role": "engineer", "name": "alice"})", Role::admin);
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string token(json_of(r).at("token").as_string());
  auto req = make_request({Method::get, "/api/v1/aircraft", std::nullopt, "", "", false});
  req.headers.push_back({"authorization", "Bearer " + token});
  EXPECT_EQ(router_.handle(req).status, 200);
  const auto list = get("/api/v1/tokens");
  EXPECT_EQ(list.body.find(token), std::string::npos);  // never shown again
  const auto id = std::to_string(json_of(r).at("id").as_int64());
  EXPECT_EQ(call({Method::delete_, "/api/v1/tokens/" + id, Role::admin, "", "", false}).status, 204);
  expect_problem(router_.handle(req), 401);
  expect_problem(post_json("/api/v1/tokens", R"({"role": "pilot"})"), 422);
  // The fixture's admin token is the only admin: it cannot be revoked.
  const auto tokens = json_of(list).at("tokens").as_array();
  for (const auto& t : tokens) {
    if (t.at("role").as_string() == "admin") {
      expect_problem(call({Method::delete_, "/api/v1/tokens/" + std::to_string(t.at("id").as_int64()), Role::admin, "",
                           "", false}),
                     409);
    }
  }
  const auto audit = json_of(get("/api/v1/audit?limit=5"));
  EXPECT_EQ(audit.at("entries").at(0).at("action").as_string(), "token.revoke");
}

TEST_F(Handlers, MetricsCountRequestsAndPoints) {
  metrics_.observe_request("/api/v1/datasets/{id}", "GET", 200, 0.002);
  const auto r = get("/metrics", Role::engineer);
  ASSERT_EQ(r.status, 200);
  EXPECT_NE(r.body.find("rotary_http_requests_total{route=\"/api/v1/datasets/{id}\",method=\"GET\",status=\"200\"} 1"),
            std::string::npos)
      << r.body;
  EXPECT_NE(r.body.find("rotary_http_request_duration_seconds_bucket{le=\"0.0025\"} 1"), std::string::npos);
  EXPECT_NE(r.body.find("rotary_points_stored 0"), std::string::npos);
}

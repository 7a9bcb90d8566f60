// Runs, rigs and events through the router: validation naming the field, roles,
// states that refuse an action, and a run carried out by the in-process rig.
#include <thread>

#include "tests/unit/api/api_fixture.hpp"

using namespace rotary;
using rotary::test::ApiFixture;

namespace {

class RunRoutes : public ApiFixture {
 protected:
  std::int64_t configuration() {
    return create_configuration(create_gtm(), R"({"name":"BWHV","model":{"span_m":0.8,"mass_kg":1.5}})");
  }
  std::string run_body(std::int64_t config, const std::string& extra = "") {
    return R"({"configuration_id":)" + std::to_string(config) +
           R"(,"matrix":{"alpha_deg":[10,40],"beta_deg":[0],"omega_b_2v":[0,0.2]},"revolutions":4,"sample_rate_hz":400,"pace":"fast")" +
           extra + "}";
  }
  boost::json::value wait_run(std::int64_t id, const std::string& state) {
    for (int i = 0; i < 2000; ++i) {
      auto v = json_of(get("/api/v1/runs/" + std::to_string(id)));
      if (v.at("state").as_string() == state) return v;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ADD_FAILURE() << "run " << id << " never became " << state;
    return nullptr;
  }
  // A 422 that names `field`.
  void expect_field(const api::Response& r, const std::string& field) {
    expect_problem(r, 422);
    EXPECT_EQ(json_of(r).at("field").as_string(), field) << r.body;
  }
};

}  // namespace

TEST_F(RunRoutes, AConfigurationKeepsItsModelGeometryOverTheDefaults) {
  const auto id = configuration();
  const auto v = json_of(get("/api/v1/configurations/" + std::to_string(id)));
  const auto& m = v.at("model");
  EXPECT_EQ(m.at("span_m").as_double(), 0.8);
  EXPECT_EQ(m.at("mass_kg").as_double(), 1.5);
  EXPECT_GT(m.at("chord_m").as_double(), 0.0) << "what was not given keeps its default";
  EXPECT_FALSE(v.at("model_is_default").as_bool());
  const auto aircraft = json_of(get("/api/v1/aircraft")).at("aircraft").at(0).at("id").as_int64();
  const std::string base = "/api/v1/aircraft/" + std::to_string(aircraft) + "/configurations";
  expect_field(post_json(base, R"({"name":"X","model":{"span_m":-1}})", store::Role::operator_), "model.span_m");
  expect_field(post_json(base, R"({"name":"X","model":{"cg_m":[0,0]}})", store::Role::operator_), "model.cg_m");
  expect_field(post_json(base, R"({"name":"X","model":{"wingspan":1}})", store::Role::operator_), "model.wingspan");
}

TEST_F(RunRoutes, ARunIsQueuedRunAndItsPointsJoinTheDataset) {
  const auto config = configuration();
  auto r = post_json("/api/v1/runs", run_body(config, R"(,"kind":"tare")"), store::Role::operator_);
  ASSERT_EQ(r.status, 202) << r.body;
  EXPECT_EQ(json_of(r).at("state"), "queued");
  r = post_json("/api/v1/runs", run_body(config), store::Role::operator_);
  ASSERT_EQ(r.status, 202) << r.body;
  const auto id = json_of(r).at("id").as_int64();
  const auto run = wait_run(id, "completed");
  EXPECT_EQ(run.at("points_done").as_int64(), 6);  // the zero, 4 set-points, the closing zero
  EXPECT_TRUE(run.at("next_point").is_null());
  EXPECT_EQ(run.at("started_by"), "test");
  const auto points = json_of(get("/api/v1/runs/" + std::to_string(id) + "/points"));
  ASSERT_EQ(points.at("points").as_array().size(), 6u);
  EXPECT_EQ(points.at("points").at(0).at("kind"), "zero");
  EXPECT_EQ(points.at("points").at(5).at("kind"), "zero");
  const auto dataset = run.at("dataset_id").as_int64();
  const auto d = json_of(get("/api/v1/datasets/" + std::to_string(dataset) + "/points"));
  ASSERT_EQ(d.at("points").as_array().size(), 4u);
  EXPECT_TRUE(d.at("points").at(0).at("uncertainty").is_object());
  EXPECT_EQ(d.at("points").at(0).at("flag_names").as_array().size(), 0u) << "a tare was measured";
  // Finished runs refuse abort and resume; they can be reduced again.
  expect_problem(post_json("/api/v1/runs/" + std::to_string(id) + "/abort", "", store::Role::operator_), 409);
  expect_problem(post_json("/api/v1/runs/" + std::to_string(id) + "/resume", "", store::Role::operator_), 409);
  r = post_json("/api/v1/runs/" + std::to_string(id) + "/reduce", "", store::Role::operator_);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(json_of(r).at("points_reduced").as_int64(), 6);
  const auto listed = json_of(get("/api/v1/runs?state=completed"));
  EXPECT_EQ(listed.at("runs").as_array().size(), 2u);
  EXPECT_TRUE(json_of(get("/api/v1/runs?state=failed")).at("runs").as_array().empty());
  // A state no run can be in is a mistake to say, not an empty list to return.
  const auto bad_state = get("/api/v1/runs?state=done");
  expect_problem(bad_state, 400);
  EXPECT_NE(bad_state.body.find("not 'done'"), std::string::npos) << bad_state.body;
  expect_problem(get("/api/v1/runs/999"), 404);
}

TEST_F(RunRoutes, BadRunRequestsNameTheField) {
  const auto config = configuration();
  const std::string c = std::to_string(config);
  const auto post = [&](const std::string& body) { return post_json("/api/v1/runs", body, store::Role::operator_); };
  expect_field(post(R"({"configuration_id":999,"matrix":{"alpha_deg":[0],"beta_deg":[0],"omega_b_2v":[0]}})"),
               "configuration_id");
  expect_field(
      post(R"({"configuration_id":)" + c + R"(,"matrix":{"alpha_deg":[0,95],"beta_deg":[0],"omega_b_2v":[0]}})"),
      "matrix.alpha_deg[1]");
  expect_field(post(R"({"configuration_id":)" + c + R"(,"matrix":{"alpha_deg":[0],"beta_deg":[],"omega_b_2v":[0]}})"),
               "matrix.beta_deg");
  expect_field(
      post(R"({"configuration_id":)" + c + R"(,"matrix":{"alpha_deg":[0],"beta_deg":[0],"omega_b_2v":["x"]}})"),
      "matrix.omega_b_2v[0]");
  expect_field(post(run_body(config, R"(,"kind":"static")")), "kind");
  expect_field(post(run_body(config, R"(,"revolutions":0)")), "revolutions");
  expect_field(post(run_body(config, R"(,"sample_rate_hz":1e6)")), "sample_rate_hz");
  expect_field(post(run_body(config, R"(,"rig":"a b")")), "rig");
  expect_field(post(run_body(config, R"(,"truth":{"model":"f16"})")), "truth.model");
  expect_field(post(run_body(config, R"(,"truth":{"dataset_id":77})")), "truth.dataset_id");
  expect_field(post(run_body(config, R"(,"tunnel":{"velocity_m_s":500})")), "tunnel.velocity_m_s");
  expect_field(post(run_body(config, R"(,"seeds":3)")), "seeds");
  expect_problem(post("{"), 400);
  expect_problem(post_json("/api/v1/runs", run_body(config), store::Role::engineer), 403);
  EXPECT_EQ(json_of(get("/api/v1/runs")).at("runs").as_array().size(), 0u) << "nothing was queued";
}

TEST_F(RunRoutes, AQueuedExternalRunCanBeAbortedAndResumed) {
  const auto config = configuration();
  auto r =
      post_json("/api/v1/runs", run_body(config, R"(,"source":"external","rig":"tunnel-a")"), store::Role::operator_);
  ASSERT_EQ(r.status, 202) << r.body;
  const auto id = json_of(r).at("id").as_int64();
  wait_run(id, "running");  // waiting for its rig to connect
  r = post_json("/api/v1/runs/" + std::to_string(id) + "/abort", "", store::Role::operator_);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(json_of(r).at("state"), "aborted");
  r = post_json("/api/v1/runs/" + std::to_string(id) + "/resume", "", store::Role::operator_);
  ASSERT_EQ(r.status, 202) << r.body;
  wait_run(id, "running");
  EXPECT_EQ(post_json("/api/v1/runs/" + std::to_string(id) + "/abort", "", store::Role::operator_).status, 200);
  const auto audit = json_of(get("/api/v1/audit"));
  int run_actions = 0;
  for (const auto& e : audit.at("entries").as_array())
    run_actions += e.at("action").as_string().starts_with("run.") ? 1 : 0;
  EXPECT_EQ(run_actions, 4) << "start, abort, resume, abort";
}

TEST_F(RunRoutes, ACalibrationMustBeSixBySixAndInvertible) {
  const auto put = [&](const std::string& body) {
    return call({api::Method::put, "/api/v1/rigs/sim-1/calibration", store::Role::operator_, body, "application/json"});
  };
  std::string identity = "[";
  for (int i = 0; i < 6; ++i) {
    identity += i ? ",[" : "[";
    for (int j = 0; j < 6; ++j) identity += std::string(j ? "," : "") + (i == j ? "0.01" : "0");
    identity += "]";
  }
  identity += "]";
  auto r = put(R"({"interactions":)" + identity + "}");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(json_of(r).at("calibration").at("interactions").at(2).at(2).as_double(), 0.01);
  expect_field(put(R"({"interactions":[[1,2,3]]})"), "interactions");
  std::string singular = identity;
  singular.replace(singular.find("0.01"), 4, "0.00");
  expect_field(put(R"({"interactions":)" + singular + "}"), "interactions");
  expect_problem(call({api::Method::put, "/api/v1/rigs/sim-1/calibration", store::Role::engineer,
                       R"({"interactions":)" + identity + "}", "application/json"}),
                 403);
  const auto rigs = json_of(get("/api/v1/rigs"));
  EXPECT_EQ(rigs.at("rigs").as_array().size(), 1u);
}

TEST_F(RunRoutes, TheEventStreamIsAFeedOfServerSentEvents) {
  auto r = get("/api/v1/events");
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/event-stream");
  ASSERT_NE(r.events, nullptr);
  hub_.publish("run", R"({"id":1})");
  std::string text;
  EXPECT_TRUE(r.events->next(text));
  EXPECT_EQ(text, "id: 1\nevent: run\ndata: {\"id\":1}\n\n");
  // Resuming after event 1 gives only what came later.
  hub_.publish("point", "{}");
  text.clear();
  api::Request req = make_request({api::Method::get, "/api/v1/events", store::Role::engineer, "", "", false});
  req.headers.push_back({"last-event-id", "1"});
  auto resumed = router_.handle(req);
  ASSERT_NE(resumed.events, nullptr);
  resumed.events->next(text);
  EXPECT_EQ(text, "id: 2\nevent: point\ndata: {}\n\n");
  req.headers.back().value = "x";
  expect_problem(router_.handle(req), 400);
  r.events->close();
  text.clear();
  EXPECT_FALSE(r.events->next(text)) << "a closed feed ends";
}

TEST_F(RunRoutes, AClientCanAskForPredictionsInDetail) {
  auto detailed = get("/api/v1/events?detail=prediction");
  auto compact = get("/api/v1/events");
  ASSERT_NE(detailed.events, nullptr);
  ASSERT_NE(compact.events, nullptr);
  EXPECT_TRUE(hub_.wants_detail("prediction"));
  hub_.publish("prediction", R"({"modes":[]})", std::make_shared<const std::string>(R"({"modes":[],"curves":{}})"));
  std::string text;
  detailed.events->next(text);
  EXPECT_EQ(text, "id: 1\nevent: prediction\ndata: {\"modes\":[],\"curves\":{}}\n\n");
  text.clear();
  compact.events->next(text);
  EXPECT_EQ(text, "id: 1\nevent: prediction\ndata: {\"modes\":[]}\n\n");
  // Naming a type twice is asking once.
  auto twice = get("/api/v1/events?detail=prediction,prediction");
  ASSERT_NE(twice.events, nullptr);
  twice.events->close();
  for (const auto* bad : {"/api/v1/events?detail=point", "/api/v1/events?detail=prediction,",
                          "/api/v1/events?detail=", "/api/v1/events?detail=Prediction"}) {
    const auto r = get(bad);
    expect_problem(r, 400);
    EXPECT_EQ(json_of(r).at("field").as_string(), "detail") << bad;
  }
  detailed.events->close();
  compact.events->close();
}

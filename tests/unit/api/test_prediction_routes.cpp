// Predictions through the router: the live one after an import, an inline mass
// case, the choice of mass case, and recomputation announced on the event hub.
#include <thread>

#include "tests/unit/api/api_fixture.hpp"

using namespace rotary;
using rotary::test::ApiFixture;

namespace {

class PredictionRoutes : public ApiFixture {
 protected:
  std::int64_t import_neutral() {
    return import_csv(create_gtm(), test::read_text(test::gtm_dir() / "rb_neutral.csv"));
  }
  static const boost::json::value* stable_right(const boost::json::value& v) {
    for (const auto& m : v.at("modes").as_array()) {
      if (m.at("direction") == "right" && m.at("stable").as_bool()) return &m;
    }
    return nullptr;
  }
};

}  // namespace

TEST_F(PredictionRoutes, TheLivePredictionOfAnImportedTable) {
  const auto dataset = import_neutral();
  const auto r = get("/api/v1/datasets/" + std::to_string(dataset) + "/prediction", store::Role::engineer);
  ASSERT_EQ(r.status, 200) << r.body;
  const auto v = json_of(r);
  EXPECT_EQ(v.at("points_used").as_int64(), 4347);
  const auto* m = stable_right(v);
  ASSERT_NE(m, nullptr);
  EXPECT_NEAR(m->at("alpha_deg").as_double(), 37.6, 0.051);  // docs/DESIGN.md's worked example, to 0.1°
  EXPECT_GT(m->at("velocity_m_s").as_double(), 0.0);
  EXPECT_FALSE(v.at("curves").at("right").at("equilibria").as_array().empty());
  EXPECT_TRUE(v.at("computed_at").is_string());
  expect_problem(get("/api/v1/datasets/" + std::to_string(dataset) + "/prediction?mass_case=99"), 404);
  expect_problem(get("/api/v1/datasets/" + std::to_string(dataset) + "/prediction?mass_case=x"), 400);
  expect_problem(get("/api/v1/datasets/999/prediction"), 404);
}

// Moving the cg aft (less nose-down Cm about it) and adding mass moves the mode:
// the on-site evaluation an engineer makes while the tunnel runs.
TEST_F(PredictionRoutes, AnInlineMassCaseMovesTheModes) {
  const auto dataset = import_neutral();
  const std::string target = "/api/v1/datasets/" + std::to_string(dataset) + "/predict";
  const auto base = json_of(get("/api/v1/datasets/" + std::to_string(dataset) + "/prediction"));
  const auto r = post_json(target,
                           R"({"name":"aft cg","mass_kg":26.19,"ixx_kg_m2":1.655,"iyy_kg_m2":6.311,"izz_kg_m2":7.575,)"
                           R"("ixz_kg_m2":0.371,"cg_x_frac_chord":0.30,"altitude_m":1219.2})",
                           store::Role::engineer);
  ASSERT_EQ(r.status, 200) << r.body;
  const auto inline_prediction = json_of(r);  // kept: stable_right points into it
  const auto* moved = stable_right(inline_prediction);
  const auto* was = stable_right(base);
  ASSERT_TRUE(moved && was);
  EXPECT_GT(std::abs(moved->at("alpha_deg").as_double() - was->at("alpha_deg").as_double()), 0.1);
  const auto bad = post_json(target,
                             R"({"name":"x","mass_kg":-1,"ixx_kg_m2":1,"iyy_kg_m2":1,"izz_kg_m2":1,)"
                             R"("ixz_kg_m2":0,"cg_x_frac_chord":0.25,"altitude_m":0})",
                             store::Role::engineer);
  expect_problem(bad, 422);
  EXPECT_EQ(json_of(bad).at("field").as_string(), "mass_kg");
}

TEST_F(PredictionRoutes, StoredPointsAreFollowedByAnAnnouncedPrediction) {
  auto sub = hub_.subscribe(100'000);
  events::SubscriptionOptions with_curves;
  with_curves.detail = {"prediction"};
  auto detailed = hub_.subscribe(with_curves);
  predictions_.start();
  const auto dataset = import_neutral();
  bool announced = false;
  for (int i = 0; i < 2000 && !announced; ++i) {
    std::vector<events::Event> got;
    sub->take(got);
    for (const auto& e : got) {
      if (e.type != "prediction") continue;
      EXPECT_EQ(e.detail, nullptr) << "a compact subscriber gets no curves";
      const auto v = boost::json::parse(e.data);
      EXPECT_FALSE(v.as_object().contains("curves"));
      announced = v.at("dataset_id").as_int64() == dataset && v.at("points_used").as_int64() == 4347;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(announced);
  // Whoever heard the event reads that computation at once, whether or not the
  // keeper has stored it yet: the answer names the points it covers.
  const auto live = json_of(get("/api/v1/datasets/" + std::to_string(dataset) + "/prediction"));
  EXPECT_EQ(live.at("source").as_string(), "live");
  EXPECT_EQ(live.at("point_count").as_int64(), 4347);
  EXPECT_TRUE(live.at("computed_at").is_string());
  // A subscriber that asked for the detail got that same answer with the event of
  // that computation: nothing left to fetch.
  std::vector<events::Event> got;
  detailed->take(got);
  const events::Event* same = nullptr;
  for (const auto& e : got) {
    if (e.type != "prediction" || !e.detail) continue;
    if (boost::json::parse(e.data).at("computed_at") == live.at("computed_at")) same = &e;
  }
  ASSERT_NE(same, nullptr) << "no detailed event of the computation GET answered";
  EXPECT_EQ(boost::json::parse(same->text()), live);
  predictions_.stop();
  // A hundred changes before the worker gets to them are one computation, not a
  // queue of a hundred.
  runs::PredictionService later(store_, hub_, log_);
  for (int i = 0; i < 100; ++i) later.dataset_changed(dataset);
  later.start();
  for (int i = 0; i < 2000 && later.computed() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(later.computed(), 1u);
}

// A sweep of the cg: the value of the stored mass case gives exactly the live
// prediction, other values move the mode (Cm about the cg changes by Δ·CZ), and a
// value that breaks the mass case is refused naming it.
TEST_F(PredictionRoutes, SensitivityToTheCgSweepsTheModes) {
  const auto dataset = import_neutral();
  const std::string target = "/api/v1/datasets/" + std::to_string(dataset) + "/sensitivity";
  const auto r = post_json(target, R"({"mass_case":1,"parameter":"cg_x_frac_chord","values":[0.20,0.2199,0.24]})",
                           store::Role::engineer);
  ASSERT_EQ(r.status, 200) << r.body;
  const auto v = json_of(r);
  const auto& results = v.at("results").as_array();
  ASSERT_EQ(results.size(), 3u);
  std::vector<double> alphas;
  for (const auto& res : results) {
    for (const auto& m : res.at("modes").as_array()) {
      if (m.at("direction") == "right" && m.at("stable").as_bool()) alphas.push_back(m.at("alpha_deg").as_double());
    }
  }
  ASSERT_EQ(alphas.size(), 3u);
  EXPECT_NEAR(alphas[1], 37.6, 0.3) << "the stored mass case's own cg gives the worked example";
  const auto live = json_of(get("/api/v1/datasets/" + std::to_string(dataset) + "/prediction"));
  EXPECT_EQ(results[1].at("modes"), live.at("modes"));
  EXPECT_NE(alphas[0], alphas[1]);
  EXPECT_NE(alphas[2], alphas[1]);
  const auto bad =
      post_json(target, R"({"mass_case":1,"parameter":"mass_kg","values":[20,-5]})", store::Role::engineer);
  expect_problem(bad, 422);
  EXPECT_EQ(json_of(bad).at("field").as_string(), "values[1]");
  expect_problem(post_json(target, R"({"mass_case":1,"parameter":"wingspan","values":[1]})"), 422);
  expect_problem(post_json(target, R"({"mass_case":7,"parameter":"mass_kg","values":[1]})"), 422);
}

// The GTM T2's four tables as one configuration: with pro-spin-right controls a
// right spin is predicted, with recovery-right controls none (docs/DESIGN.md: they give
// only a left spin), so the right spin is recoverable; below the spin α the
// recovery controls' yawing moment is reported point by point.
TEST_F(PredictionRoutes, TheGtmRightSpinIsRecoverable) {
  const auto aircraft = create_gtm();
  for (const char* t : {"rb_neutral.csv", "rb_prospin_right.csv", "rb_recovery_right.csv"}) {
    const auto r =
        post_csv("/api/v1/aircraft/" + std::to_string(aircraft) + "/import", test::read_text(test::gtm_dir() / t));
    ASSERT_EQ(r.status, 201) << r.body;
  }
  const auto config =
      json_of(get("/api/v1/aircraft/" + std::to_string(aircraft))).at("configurations").at(0).at("id").as_int64();
  const auto r = get("/api/v1/configurations/" + std::to_string(config) + "/recovery", store::Role::engineer);
  ASSERT_EQ(r.status, 200) << r.body;
  const auto v = json_of(r);
  const auto& right = v.at("directions").at(0);
  EXPECT_EQ(right.at("direction"), "right");
  EXPECT_TRUE(right.at("controls").at("pro_spin").at("spin").as_bool());
  EXPECT_FALSE(right.at("controls").at("recovery").at("spin").as_bool());
  EXPECT_TRUE(right.at("controls").at("neutral").at("spin").as_bool());
  EXPECT_EQ(right.at("verdict"), "recoverable with recovery controls");
  const auto& map = right.at("recovery_cn_map").as_array();
  ASSERT_FALSE(map.empty());
  for (const auto& row : map) {
    EXPECT_LE(row.at("alpha_deg").as_double(), right.at("pro_spin_alpha_deg").as_double());
    for (const auto& p : row.at("points").as_array()) {
      const double cn = p.at("Cn").as_double();
      EXPECT_EQ(p.at("effect"), cn < 0.0 ? "damping" : "autorotative");
    }
  }
  // Left: the recovery-right controls are pro-spin for a left spin (a left spin at
  // α 42.8°), the pro-spin-right ones stop it.
  const auto& left = v.at("directions").at(1);
  EXPECT_TRUE(left.at("controls").at("pro_spin").at("spin").as_bool());
  EXPECT_NEAR(left.at("pro_spin_alpha_deg").as_double(), 42.8, 0.5);
  EXPECT_FALSE(left.at("controls").at("recovery").at("spin").as_bool());
  EXPECT_EQ(left.at("verdict"), "recoverable with recovery controls");
  expect_problem(get("/api/v1/configurations/999/recovery"), 404);
}

// The process holds the latest computation of the datasets being measured, not of
// every dataset it ever predicted: past 64, those already stored are let go, and a
// reader gets the stored prediction, which is the same.
TEST_F(PredictionRoutes, OnlyTheLatestComputationsOfSoManyDatasetsAreHeld) {
  const auto aircraft = create_gtm();
  const std::string table =
      "alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn\n"
      "0,0,0,0.1,0,-0.2,0,0.01,0\n10,0,0,0.05,0,-0.9,0,-0.02,0\n";
  std::vector<std::int64_t> datasets;
  for (int i = 0; i < 80; ++i) {
    const auto r =
        post_csv("/api/v1/aircraft/" + std::to_string(aircraft) + "/import?config=c" + std::to_string(i), table);
    ASSERT_EQ(r.status, 201) << r.body;
    datasets.push_back(json_of(r).at("datasets").at(0).at("id").as_int64());
    predictions_.compute(datasets.back());
  }
  EXPECT_LE(predictions_.held(), 64u);
  EXPECT_GE(predictions_.held(), 1u) << "the newest is held";
  const auto first = get("/api/v1/datasets/" + std::to_string(datasets.front()) + "/prediction", store::Role::engineer);
  ASSERT_EQ(first.status, 200) << "a dataset let go is read from the store: " << first.body;
  EXPECT_EQ(json_of(first).at("points_used").as_int64(), 2);
}

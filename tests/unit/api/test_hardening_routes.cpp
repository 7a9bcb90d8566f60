// What the API does at its edges: rig registration (a secret shown once, only its
// stored key kept), Idempotency-Key on imports and runs, a full disk said as 507,
// the export limit, a revoked token's event streams ended, the database check.
#include "acquisition/rig_auth.hpp"
#include "server/api/export_limit.hpp"
#include "server/store/run_repository.hpp"
#include "tests/unit/api/api_fixture.hpp"

namespace hardening {  // named: the unity build puts this beside the other route tests

using namespace rotary;
using rotary::test::ApiFixture;

class Hardening : public ApiFixture {
 protected:
  const std::string table =
      "config,alpha_deg,beta_deg,omega_b_2v,CX,CY,CZ,Cl,Cm,Cn\n"
      "BWHV,0,0,0,0.1,0,-0.2,0,0.01,0\nBWHV,10,0,0,0.05,0,-0.9,0,-0.02,0\n";
  api::Response import_with_key(std::int64_t aircraft, const std::string& body, const std::string& key) {
    return call({api::Method::post, "/api/v1/aircraft/" + std::to_string(aircraft) + "/import?config=BWHV",
                 store::Role::operator_, body, "text/csv", true},
                {{"idempotency-key", key}});
  }
  std::int64_t points_of(std::int64_t dataset) {
    return json_of(get("/api/v1/datasets/" + std::to_string(dataset))).at("points").as_int64();
  }
};

TEST_F(Hardening, ARigsSecretIsShownOnceAndOnlyItsStoredKeyKept) {
  expect_problem(post_json("/api/v1/rigs", R"({"id":"tunnel-a"})", store::Role::operator_), 403);
  auto r = post_json("/api/v1/rigs", R"({"id":"tunnel-a"})");
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string secret(json_of(r).at("secret").as_string());
  EXPECT_NO_THROW(acquisition::parse_rig_secret(secret));
  EXPECT_TRUE(json_of(r).at("registered").as_bool());
  const auto stored = store_.read([](store::Connection& c) { return store::rig_stored_key(c, "tunnel-a"); });
  ASSERT_TRUE(stored.has_value());
  EXPECT_EQ(*stored, acquisition::stored_key_hex(secret));
  EXPECT_EQ(get("/api/v1/rigs").body.find(secret), std::string::npos) << "never shown again";
  expect_problem(post_json("/api/v1/rigs", R"({"id":"tunnel-a"})"), 409);
  expect_problem(post_json("/api/v1/rigs", R"({"id":"x@in-process"})"), 422);
  r = post_json("/api/v1/rigs/tunnel-a/secret", "");
  ASSERT_EQ(r.status, 200) << r.body;
  const std::string fresh(json_of(r).at("secret").as_string());
  EXPECT_NE(fresh, secret);
  EXPECT_EQ(store_.read([](store::Connection& c) { return store::rig_stored_key(c, "tunnel-a"); }),
            acquisition::stored_key_hex(fresh));
  expect_problem(post_json("/api/v1/rigs/nobody/secret", ""), 404);
}

TEST_F(Hardening, ARetriedImportWithItsKeyIsDoneOnce) {
  const auto aircraft = create_gtm();
  const auto first = import_with_key(aircraft, table, "import-0001");
  ASSERT_EQ(first.status, 201) << first.body;
  const auto again = import_with_key(aircraft, table, "import-0001");
  EXPECT_EQ(again.status, 201);
  EXPECT_EQ(again.body, first.body) << "the first answer, again";
  bool replayed = false;
  for (const auto& h : again.headers) replayed = replayed || (h.name == "idempotent-replayed" && h.value == "true");
  EXPECT_TRUE(replayed);
  const auto dataset = json_of(first).at("datasets").at(0).at("id").as_int64();
  EXPECT_EQ(points_of(dataset), 2) << "the rows were not added twice";
  expect_problem(import_with_key(aircraft, table + "BWHV,20,0,0,0,0,-1,0,-0.05,0\n", "import-0001"), 422);
  expect_problem(import_with_key(aircraft, table, std::string(300, 'k')), 400);
  ASSERT_EQ(import_with_key(aircraft, table, "import-0002").status, 201);
  EXPECT_EQ(points_of(dataset), 4) << "a new key is a new import";
}

TEST_F(Hardening, ARetriedRunCreationWithItsKeyQueuesOneRun) {
  const auto config = create_configuration(create_gtm(), R"({"name":"BWHV","components":["B","W","H","V"]})");
  const std::string body = R"({"configuration_id":)" + std::to_string(config) +
                           R"(,"matrix":{"alpha_deg":[10],"beta_deg":[0],"omega_b_2v":[0]},"pace":"fast"})";
  const auto post = [&] {
    return call({api::Method::post, "/api/v1/runs", store::Role::operator_, body, "application/json", true},
                {{"idempotency-key", "run-7"}});
  };
  const auto a = post();
  const auto b = post();
  ASSERT_EQ(a.status, 202) << a.body;
  EXPECT_EQ(b.body, a.body);
  EXPECT_EQ(json_of(get("/api/v1/runs")).at("runs").as_array().size(), 1u);
}

TEST_F(Hardening, AFullDiskIs507AndKeepsWhatWasStored) {
  const auto aircraft = create_gtm();
  const auto dataset = import_csv(aircraft, table);
  // SQLite answers SQLITE_FULL past max_page_count, as it does when the disk is full.
  const auto pages = store_.read([](store::Connection& c) {
    store::Statement st(c, "PRAGMA page_count");
    st.step();
    return st.get_int64(0);
  });
  store_.write([&](store::Connection& c) { c.exec("PRAGMA max_page_count = " + std::to_string(pages)); });
  std::string big = table;
  for (int i = 0; i < 2000; ++i) {
    big += "BWHV," + std::to_string(11 + i % 70) + "," + std::to_string(i / 70) + ",0.1,0,0,0,0,0,0\n";
  }
  const auto r = post_csv("/api/v1/aircraft/" + std::to_string(aircraft) + "/import?config=full", big);
  expect_problem(r, 507);
  EXPECT_NE(r.body.find("disk is full"), std::string::npos) << r.body;
  EXPECT_EQ(points_of(dataset), 2) << "what was stored before is all there";
  store_.write([&](store::Connection& c) { c.exec("PRAGMA max_page_count = 1073741823"); });
  EXPECT_EQ(post_csv("/api/v1/aircraft/" + std::to_string(aircraft) + "/import?config=full", big).status, 201);
}

TEST_F(Hardening, ExportsBeyondTheLimitAreToldToComeBack) {
  const auto dataset = import_csv(create_gtm(), table);
  api::ExportLimit limit(1);
  services_.exports = &limit;
  const auto target = "/api/v1/datasets/" + std::to_string(dataset) + "/points?format=csv";
  api::Response held = router_.handle(make_request({api::Method::get, target, store::Role::engineer, "", "", false}));
  ASSERT_EQ(held.status, 200);
  EXPECT_EQ(limit.active(), 1u) << "a streaming export holds its place";
  const auto refused = get(target, store::Role::engineer);
  expect_problem(refused, 503);
  bool retry = false;
  for (const auto& h : refused.headers) retry = retry || h.name == "retry-after";
  EXPECT_TRUE(retry);
  held = {};  // the client has its export (or went away)
  EXPECT_EQ(limit.active(), 0u);
  EXPECT_EQ(get(target, store::Role::engineer).status, 200);
  services_.exports = nullptr;
}

TEST_F(Hardening, RevokingATokenEndsTheEventStreamsOpenedWithIt) {
  const auto created = json_of(post_json("/api/v1/tokens", R"({"role":"engineer","name":"watcher"})"));
  const std::string token(created.at("token").as_string());
  auto req = make_request({api::Method::get, "/api/v1/events", std::nullopt, "", "", false});
  req.headers.push_back({"authorization", "Bearer " + token});
  auto stream = router_.handle(req);
  ASSERT_TRUE(stream.events);
  auto other = router_.handle(make_request({api::Method::get, "/api/v1/events", store::Role::engineer, "", "", false}));
  ASSERT_TRUE(other.events);
  std::string out;
  EXPECT_TRUE(stream.events->next(out));
  const auto revoke = "/api/v1/tokens/" + std::to_string(created.at("id").as_int64());
  ASSERT_EQ(call({api::Method::delete_, revoke, store::Role::admin, "", "", false}).status, 204);
  out.clear();
  while (stream.events->next(out)) {
    ADD_FAILURE() << "the revoked token's stream goes on";
    break;
  }
  out.clear();
  EXPECT_TRUE(other.events->next(out)) << "another token's stream carries on";
}

TEST_F(Hardening, TheDatabaseCheckIsReportedInHealth) {
  const auto r = call({api::Method::post, "/api/v1/admin/check", store::Role::admin, "", "", true});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(json_of(r).at("ok").as_bool());
  EXPECT_EQ(json_of(r).at("kind"), "integrity_check");
  const auto health = json_of(get("/api/v1/health", std::nullopt));
  EXPECT_EQ(health.at("integrity").at("ok"), true);
  EXPECT_EQ(health.at("status"), "ok");
  expect_problem(call({api::Method::post, "/api/v1/admin/check", store::Role::operator_, "", "", true}), 403);
}

}  // namespace hardening

namespace hardening {

// The storage's own failures, each said as what happened, from a handler that meets them.
TEST_F(Hardening, StorageFailuresAreSaidAsWhatHappened) {
  const auto failing = [&](std::function<void()> fail) {
    std::vector<api::Route> routes;
    routes.push_back({api::Method::get, "/x", api::Permission::any_role(), 0, "fails",
                      [fail](api::Services&, const api::RouteContext&) -> api::Response {
                        fail();
                        return {};
                      }});
    const api::Router router(services_, std::move(routes));
    return router.handle(make_request({api::Method::get, "/x", store::Role::engineer, "", "", false}));
  };
  auto r = failing([] { throw store::SqliteError(13, 13, "database or disk is full"); });
  expect_problem(r, 507);
  r = failing([] { throw store::SqliteError(14, 14, "unable to open database file"); });
  expect_problem(r, 503);
  EXPECT_NE(r.body.find("file descriptor"), std::string::npos) << r.body;
  r = failing([] { throw std::system_error(std::make_error_code(std::errc::too_many_files_open), "open"); });
  expect_problem(r, 503);
  bool retry = false;
  for (const auto& h : r.headers) retry = retry || h.name == "retry-after";
  EXPECT_TRUE(retry);
  r = failing([] { throw store::SqliteError(11, 11, "database disk image is malformed"); });
  expect_problem(r, 500);
  EXPECT_NE(r.body.find("POST /api/v1/admin/check"), std::string::npos) << "says what to do: " << r.body;
}

}  // namespace hardening

#pragma once
// The whole request path without a socket: an in-memory store, a token per role,
// and the router, called with plain Request values.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <boost/json/parse.hpp>

#include <chrono>
#include <map>
#include <thread>

#include "server/api/auth.hpp"
#include "server/api/metrics.hpp"
#include "server/api/router.hpp"
#include "server/events/event_hub.hpp"
#include "server/runs/prediction_service.hpp"
#include "server/runs/run_manager.hpp"
#include "server/simulations/simulation_service.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"
#include "tests/support/test_paths.hpp"

namespace rotary::test {

class ApiFixture : public ::testing::Test {
 protected:
  ApiFixture()
      : store_({":memory:"}),
        log_(std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>())),
        predictions_(store_, hub_, log_),
        runs_(store_, hub_, log_, run_options()),
        simulations_(store_, hub_, log_),
        services_{store_, tokens_, metrics_, log_, "test", &runs_, &hub_, &predictions_, &simulations_},
        router_(services_, api::api_routes()) {
    for (auto role : {store::Role::admin, store::Role::operator_, store::Role::engineer}) {
      const std::string t = api::generate_token();
      token_[role] = t;
      store_.write([&](store::Connection& c) { store::insert_token(c, "test", role, api::sha256_hex(t)); });
    }
    tokens_.replace(store_.read([](store::Connection& c) { return store::list_active_tokens(c); }));
  }

  runs::RunManagerOptions run_options() {
    runs::RunManagerOptions o;
    o.dataset_changed = [this](store::Id id) { predictions_.dataset_changed(id); };
    return o;
  }

  struct Call {
    api::Method method = api::Method::get;
    std::string target;
    std::optional<store::Role> role = store::Role::admin;
    std::string body;
    std::string content_type;
    bool with_length = true;
  };

  api::Request make_request(const Call& c) {
    api::Request req;
    req.method = c.method;
    req.target = c.target;
    req.request_id = "test-1";
    if (c.role) req.headers.push_back({"authorization", "Bearer " + token_.at(*c.role)});
    if (!c.content_type.empty()) req.headers.push_back({"content-type", c.content_type});
    if (c.with_length) req.headers.push_back({"content-length", std::to_string(c.body.size())});
    req.body = c.body;
    req.body_expected = c.with_length;
    return req;
  }

  // A streamed body is taken whole, as a client would read it.
  api::Response call(const Call& c, const std::vector<api::Header>& headers = {}) {
    auto req = make_request(c);
    req.headers.insert(req.headers.end(), headers.begin(), headers.end());
    api::Response r = router_.handle(req);
    if (r.stream) {
      while (r.stream(r.body)) {
      }
      r.stream = nullptr;
    }
    return r;
  }

  api::Response get(const std::string& target, std::optional<store::Role> role = store::Role::admin) {
    return call({api::Method::get, target, role, "", "", false});
  }
  api::Response post_json(const std::string& target, const std::string& body,
                          std::optional<store::Role> role = store::Role::admin) {
    return call({api::Method::post, target, role, body, "application/json"});
  }
  api::Response post_csv(const std::string& target, const std::string& body,
                         std::optional<store::Role> role = store::Role::operator_) {
    return call({api::Method::post, target, role, body, "text/csv"});
  }

  static boost::json::value json_of(const api::Response& r) { return boost::json::parse(r.body); }

  // Every error is problem+json with the four members and the matching status.
  static void expect_problem(const api::Response& r, int status) {
    EXPECT_EQ(r.status, status) << r.body;
    EXPECT_EQ(r.content_type, "application/problem+json") << r.body;
    const auto v = boost::json::parse(r.body);
    ASSERT_TRUE(v.is_object());
    EXPECT_TRUE(v.at("type").is_string());
    EXPECT_TRUE(v.at("title").is_string());
    EXPECT_EQ(v.at("status").as_int64(), status);
    EXPECT_TRUE(v.at("detail").is_string());
  }

  // A queued simulation's record once it has completed or failed (the service must
  // have been started).
  boost::json::value wait_simulation(std::int64_t id) {
    for (int i = 0; i < 3000; ++i) {
      auto v = json_of(get("/api/v1/simulations/" + std::to_string(id)));
      const auto state = v.at("state").as_string();
      if (state == "completed" || state == "failed") return v;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ADD_FAILURE() << "simulation " << id << " did not finish";
    return nullptr;
  }

  // The first dataset that importing the coefficient table `csv` into the aircraft made.
  std::int64_t import_csv(std::int64_t aircraft, const std::string& csv) {
    const auto r = post_csv("/api/v1/aircraft/" + std::to_string(aircraft) + "/import", csv);
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).at("datasets").at(0).at("id").as_int64();
  }

  std::int64_t create_configuration(std::int64_t aircraft, const std::string& body) {
    const auto r =
        post_json("/api/v1/aircraft/" + std::to_string(aircraft) + "/configurations", body, store::Role::operator_);
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).at("id").as_int64();
  }

  std::int64_t create_gtm() {
    const auto r = post_json("/api/v1/aircraft", read_text(gtm_dir() / "aircraft.json"), store::Role::operator_);
    EXPECT_EQ(r.status, 201) << r.body;
    return json_of(r).at("id").as_int64();
  }

  store::Store store_;
  api::TokenRegistry tokens_;
  api::Metrics metrics_;
  std::shared_ptr<spdlog::logger> log_;
  events::EventHub hub_;
  runs::PredictionService predictions_;  // not started: tests compute on demand or start it
  runs::RunManager runs_;
  simulations::SimulationService simulations_;  // not started: tests start it when they need it
  api::Services services_;
  api::Router router_;
  std::map<store::Role, std::string> token_;
};

}  // namespace rotary::test

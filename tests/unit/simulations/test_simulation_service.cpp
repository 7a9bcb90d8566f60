// Simulations as a service without the API: a request is made ready or refused
// naming its member, a simulation left queued by an earlier daemon is taken up again
// (or failed with the reason when it no longer can be), and a worker runs it.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <boost/json/parse.hpp>

#include <chrono>
#include <iostream>
#include <thread>

#include "server/events/event_hub.hpp"
#include "server/simulations/simulation_request.hpp"
#include "server/simulations/simulation_service.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/simulation_repository.hpp"
#include "server/store/store.hpp"
#include "tests/support/gtm_models.hpp"

using namespace rotary;

namespace {

class SimulationService : public ::testing::Test {
 protected:
  SimulationService()
      : store_({":memory:"}),
        log_(std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>())) {
    store_.write([&](store::Connection& c) {
      aircraft_ = store::insert_aircraft(c, "GTM T2", test::gtm_reference());
      store::insert_mass_case(c, aircraft_, test::gtm_full_fuel());
    });
  }

  // A glide from trim at 30 m/s for `duration_s`, on GTM's database.
  std::string glide(double duration_s, const std::string& extra = "") const {
    return R"({"aircraft_id":)" + std::to_string(aircraft_) + R"(,"duration_s":)" + std::to_string(duration_s) +
           R"(,"initial":{"kind":"trim","velocity_m_s":30})" + extra + "}";
  }

  std::string field_of(const std::string& request) {
    try {
      store_.read([&](store::Connection& c) { simulations::prepare_simulation_text(c, request); });
    } catch (const json::FieldError& e) {
      return e.field();
    }
    return "valid";
  }

  store::SimulationRecord wait_finished(store::Id id) {
    for (int i = 0; i < 3000; ++i) {
      const auto r = store_.read([&](store::Connection& c) { return *store::find_simulation(c, id); });
      if (r.state == store::SimulationState::completed || r.state == store::SimulationState::failed) return r;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ADD_FAILURE() << "simulation " << id << " did not finish";
    return {};
  }

  store::Store store_;
  std::shared_ptr<spdlog::logger> log_;
  events::EventHub hub_;
  store::Id aircraft_ = 0;
};

}  // namespace

TEST_F(SimulationService, ARequestIsMadeReadyOrRefusedNamingItsMember) {
  EXPECT_EQ(field_of(glide(5.0)), "valid");
  EXPECT_EQ(field_of(R"({"aircraft_id":999,"initial":{"kind":"trim","velocity_m_s":30}})"), "aircraft_id");
  EXPECT_EQ(field_of(glide(5.0, R"(,"stepper":"euler")")), "stepper");
  EXPECT_EQ(field_of(glide(700.0)), "duration_s");
  EXPECT_EQ(field_of(glide(5.0, R"(,"recovery_at_s":6)")), "recovery_at_s");
  EXPECT_EQ(field_of(glide(5.0, R"(,"controls":[{"t_s":2,"de_deg":0},{"t_s":1,"de_deg":-5}])")), "controls[1].t_s");
  EXPECT_EQ(field_of(glide(5.0, R"(,"typo":1)")), "typo");
  const auto ready = store_.read([&](store::Connection& c) {
    return simulations::prepare_simulation_text(c, glide(5.0, R"(,"recovery_at_s":2)"));
  });
  EXPECT_EQ(ready.aircraft_id, aircraft_);
  EXPECT_EQ(ready.inputs.duration_s, 5.0);
  EXPECT_EQ(ready.recovery_at_s, 2.0);
  EXPECT_EQ(ready.inputs.mass_case.mass_kg, test::gtm_full_fuel().mass_kg) << "the aircraft's only mass case";
}

TEST_F(SimulationService, WhatAnEarlierDaemonLeftIsTakenUpAgainOrFailedWithTheReason) {
  store::Id good = 0;
  store::Id stale = 0;
  store_.write([&](store::Connection& c) {
    good = store::insert_simulation(c, aircraft_, glide(2.0), std::nullopt);
    // Its mass case was deleted since it was queued: it cannot be prepared again.
    stale = store::insert_simulation(c, aircraft_, glide(2.0, R"(,"mass_case_id":999)"), std::nullopt);
    store::mark_simulation_running(c, stale);
  });
  simulations::SimulationService service(store_, hub_, log_);
  EXPECT_EQ(service.recover(), 1u);
  EXPECT_EQ(service.waiting(), 1u);
  const auto failed = store_.read([&](store::Connection& c) { return *store::find_simulation(c, stale); });
  EXPECT_EQ(failed.state, store::SimulationState::failed);
  ASSERT_TRUE(failed.error);
  EXPECT_NE(failed.error->find("could not be taken up again at start: mass_case_id"), std::string::npos)
      << *failed.error;
  service.start();
  const auto done = wait_finished(good);
  EXPECT_EQ(done.state, store::SimulationState::completed) << done.error.value_or("");
  EXPECT_EQ(done.history_rows, 41) << "2 s at 20 Hz, both ends";
  ASSERT_TRUE(done.metrics_json);
  EXPECT_TRUE(boost::json::parse(*done.metrics_json).as_object().contains("kind"));
}

TEST_F(SimulationService, AFullQueueRefusesInsteadOfGrowing) {
  simulations::SimulationServiceOptions options;
  options.max_waiting = 2;
  simulations::SimulationService service(store_, hub_, log_, options);  // not started: nothing leaves the queue
  const auto prepared =
      store_.read([&](store::Connection& c) { return simulations::prepare_simulation_text(c, glide(1.0)); });
  service.submit(prepared, glide(1.0), std::nullopt);
  service.submit(prepared, glide(1.0), std::nullopt);
  EXPECT_THROW(service.submit(prepared, glide(1.0), std::nullopt), simulations::QueueFull);
  EXPECT_EQ(service.waiting(), 2u);
}

TEST_F(SimulationService, ACancelStopsAQueuedOrRunningSimulationKeepingItsHistory) {
  simulations::SimulationService service(store_, hub_, log_);
  const auto submit = [&](const std::string& request) {
    auto prepared = store_.read([&](store::Connection& c) { return simulations::prepare_simulation_text(c, request); });
    return service.submit(std::move(prepared), request, std::nullopt);
  };
  // Not started: the first waits in the queue and leaves it without a history.
  const auto queued = submit(glide(1.0));
  EXPECT_EQ(service.cancel(queued), simulations::SimulationService::CancelOutcome::cancelled);
  EXPECT_EQ(service.waiting(), 0u);
  const auto q = store_.read([&](store::Connection& c) { return *store::find_simulation(c, queued); });
  EXPECT_EQ(q.state, store::SimulationState::cancelled);
  EXPECT_EQ(q.history_rows, 0);

  // A 600 s glide from 6 km (a glide sinks a few m/s: it cannot reach the ground
  // before the end, even on a machine fast enough to fly it all before the cancel
  // comes), cancelled while it runs.
  const auto running = submit(R"({"aircraft_id":)" + std::to_string(aircraft_) +
                              R"(,"duration_s":600,"ground_altitude_m":-1000,)"
                              R"("initial":{"kind":"trim","velocity_m_s":40,"altitude_m":6000}})");
  service.start();
  for (int i = 0; i < 2000; ++i) {
    const auto r = store_.read([&](store::Connection& c) { return *store::find_simulation(c, running); });
    if (r.state == store::SimulationState::running) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto asked = std::chrono::steady_clock::now();
  EXPECT_EQ(service.cancel(running), simulations::SimulationService::CancelOutcome::cancelled);
  const auto waited_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - asked).count();
  std::cout << "cancel of a running 600 s simulation answered in " << waited_ms << " ms\n";
  EXPECT_LT(waited_ms, 1000.0);  // a step is microseconds; the bound is for a loaded, sanitized build
  const auto r = store_.read([&](store::Connection& c) { return *store::find_simulation(c, running); });
  EXPECT_EQ(r.state, store::SimulationState::cancelled);
  ASSERT_TRUE(r.metrics_json);
  const auto metrics = boost::json::parse(*r.metrics_json);
  EXPECT_EQ(metrics.at("stopped"), "cancelled");
  EXPECT_GT(r.history_rows, 0);
  EXPECT_LT(r.history_rows, 12001);  // 600 s at 20 Hz would be 12001
  EXPECT_EQ(service.cancel(running), simulations::SimulationService::CancelOutcome::not_active);
}

TEST_F(SimulationService, AGlideStopsAtTheGround) {
  simulations::SimulationService service(store_, hub_, log_);
  const std::string request = R"({"aircraft_id":)" + std::to_string(aircraft_) +
                              R"(,"duration_s":120,"initial":{"kind":"trim","velocity_m_s":30,"altitude_m":300}})";
  auto prepared = store_.read([&](store::Connection& c) { return simulations::prepare_simulation_text(c, request); });
  const auto id = service.submit(prepared, request, std::nullopt);
  service.run(id, prepared);
  const auto r = store_.read([&](store::Connection& c) { return *store::find_simulation(c, id); });
  ASSERT_EQ(r.state, store::SimulationState::completed) << r.error.value_or("");
  const auto metrics = boost::json::parse(*r.metrics_json);
  EXPECT_EQ(metrics.at("stopped"), "ground");
  const auto rows = simulations::unpack_history(
      store_.read([&](store::Connection& c) { return store::simulation_history(c, id); }), r.history_rows);
  ASSERT_FALSE(rows.empty());
  EXPECT_NEAR(rows.back()[3], 0.0, 1e-6);  // altitude_m, on the ground
  // A 30 m/s glide sinks at a few m/s: 300 m take well under the 120 s asked for.
  EXPECT_LT(rows.back()[0], 120.0);
  EXPECT_GT(rows.back()[0], 300.0 / 30.0);

  // A start below the ground is refused naming the member.
  EXPECT_EQ(field_of(R"({"aircraft_id":)" + std::to_string(aircraft_) +
                     R"(,"ground_altitude_m":500,"initial":{"kind":"trim","velocity_m_s":30,"altitude_m":300}})"),
            "ground_altitude_m");
  EXPECT_EQ(field_of(glide(1.0, R"(,"outside_data":"sometimes")")), "outside_data");
}

TEST_F(SimulationService, ShutdownInterruptsARunningSimulationAndQueuesItAgain) {
  const std::string request =
      R"({"aircraft_id":)" + std::to_string(aircraft_) +
      R"(,"duration_s":600,"ground_altitude_m":-1000,"initial":{"kind":"trim","velocity_m_s":30}})";
  store::Id id = 0;
  {
    simulations::SimulationService service(store_, hub_, log_);
    auto prepared = store_.read([&](store::Connection& c) { return simulations::prepare_simulation_text(c, request); });
    id = service.submit(std::move(prepared), request, std::nullopt);
    service.start();
    for (int i = 0; i < 2000; ++i) {
      if (store_.read([&](store::Connection& c) { return store::find_simulation(c, id)->state; }) ==
          store::SimulationState::running)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    service.stop();  // does not wait out the 600 s
    const auto r = store_.read([&](store::Connection& c) { return *store::find_simulation(c, id); });
    EXPECT_EQ(r.state, store::SimulationState::queued);
    EXPECT_FALSE(r.started_at.has_value());
  }
  // The next start takes it up again, from its beginning.
  simulations::SimulationService next(store_, hub_, log_);
  EXPECT_EQ(next.recover(), 1u);
}

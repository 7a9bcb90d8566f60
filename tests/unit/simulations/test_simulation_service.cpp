// Simulations as a service without the API: a request is made ready or refused
// naming its member, a simulation left queued by an earlier daemon is taken up again
// (or failed with the reason when it no longer can be), and a worker runs it.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <boost/json/parse.hpp>

#include <chrono>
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

#pragma once
// What request handlers may use. Owned by the daemon, passed in: no globals.
#include <spdlog/fwd.h>

#include <memory>
#include <string>

#include "server/store/store_fwd.hpp"

namespace rotary::runs {
class RunManager;
class PredictionService;
}  // namespace rotary::runs
namespace rotary::events {
class EventHub;
}
namespace rotary::simulations {
class SimulationService;
}
namespace rotary::trainers {
class TrainerService;
class SessionService;
}  // namespace rotary::trainers

namespace rotary::api {

class TokenRegistry;
class ExportLimit;
class Metrics;
class WebRoot;

struct Services {
  store::Store& store;
  TokenRegistry& tokens;
  Metrics& metrics;
  std::shared_ptr<spdlog::logger> log;
  std::string version;
  // Runs and live events; absent in tests of the other routes (the routes then answer 503).
  runs::RunManager* runs = nullptr;
  events::EventHub* events = nullptr;
  runs::PredictionService* predictions = nullptr;
  simulations::SimulationService* simulations = nullptr;
  const WebRoot* web = nullptr;                  // the dashboard's files; none: / answers 404
  ExportLimit* exports = nullptr;                // none: exports are not limited (tests)
  trainers::TrainerService* trainers = nullptr;  // trainer generation; none: 503
  trainers::SessionService* sessions = nullptr;  // real-time trainer sessions; none: 503
};

}  // namespace rotary::api

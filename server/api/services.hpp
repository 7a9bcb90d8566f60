#pragma once
// What request handlers may use. Owned by the daemon, passed in: no globals.
#include <memory>
#include <string>

namespace spdlog {
class logger;
}

namespace rotary::store {
class Store;
}

namespace rotary::api {

class TokenRegistry;
class Metrics;

struct Services {
  store::Store& store;
  TokenRegistry& tokens;
  Metrics& metrics;
  std::shared_ptr<spdlog::logger> log;
  std::string version;
};

}  // namespace rotary::api

#pragma once
// The daemon's loggers: console and a rotating file under DATA_DIR/log, written by a
// background thread so that logging a request never waits for the disk.
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>
#include <memory>
#include <string>

namespace spdlog {
class logger;
namespace details {
class thread_pool;
}
}  // namespace spdlog

namespace rotary::daemon {

// Flushes the loggers every so often on a thread of its own (not spdlog's global
// registry, which would see every logger of the process).
class PeriodicFlusher {
 public:
  PeriodicFlusher(std::vector<std::shared_ptr<spdlog::logger>> loggers, std::chrono::milliseconds every);

 private:
  std::jthread thread_;
};

struct Loggers {
  std::shared_ptr<spdlog::details::thread_pool> pool;  // must outlive the loggers' use
  std::shared_ptr<spdlog::logger> main;                // "rotaryd"
  std::shared_ptr<spdlog::logger> http;                // "http": one line per request
  std::shared_ptr<spdlog::logger> store;               // "store"
  std::shared_ptr<PeriodicFlusher> flusher;            // stops first (declared last)
};

// `console_level` empty: the console shows what the file shows.
Loggers make_loggers(const std::filesystem::path& log_dir, const std::string& level, const std::string& console_level);

}  // namespace rotary::daemon

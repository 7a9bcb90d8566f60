#pragma once
// The daemon's loggers: console and a rotating file under DATA_DIR/log. File lines
// are buffered and flushed every second (warnings at once), so logging a request
// costs no system call.
#include <spdlog/fwd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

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
  std::shared_ptr<spdlog::logger> main;         // "rotaryd"
  std::shared_ptr<spdlog::logger> http;         // "http": one line per request
  std::shared_ptr<spdlog::logger> store;        // "store"
  std::shared_ptr<spdlog::logger> acquisition;  // "acquisition": runs, rigs, points
  std::shared_ptr<PeriodicFlusher> flusher;     // stops first (declared last)
};

// `console_level` empty: the console shows what the file shows.
Loggers make_loggers(const std::filesystem::path& log_dir, const std::string& level, const std::string& console_level);

}  // namespace rotary::daemon

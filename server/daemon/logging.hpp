#pragma once
// The daemon's loggers: console and a rotating file under DATA_DIR/log, written by a
// background thread so that logging a request never waits for the disk.
#include <filesystem>
#include <memory>
#include <string>

namespace spdlog {
class logger;
namespace details {
class thread_pool;
}
}  // namespace spdlog

namespace rotary::daemon {

struct Loggers {
  std::shared_ptr<spdlog::details::thread_pool> pool;  // must outlive the loggers' use
  std::shared_ptr<spdlog::logger> main;                // "rotaryd"
  std::shared_ptr<spdlog::logger> http;                // "http": one line per request
  std::shared_ptr<spdlog::logger> store;               // "store"
};

// `console_level` empty: the console shows what the file shows.
Loggers make_loggers(const std::filesystem::path& log_dir, const std::string& level, const std::string& console_level);

}  // namespace rotary::daemon

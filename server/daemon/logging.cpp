#include "server/daemon/logging.hpp"

#include <spdlog/sinks/rotating_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <condition_variable>
#include <mutex>

namespace rotary::daemon {

PeriodicFlusher::PeriodicFlusher(std::vector<std::shared_ptr<spdlog::logger>> loggers, std::chrono::milliseconds every)
    : thread_([loggers = std::move(loggers), every](const std::stop_token& st) {
        std::mutex m;
        std::condition_variable_any cv;
        std::unique_lock lock(m);
        while (!st.stop_requested()) {
          cv.wait_for(lock, st, every, [] { return false; });
          for (const auto& l : loggers) l->flush();
        }
      }) {}

Loggers make_loggers(const std::filesystem::path& log_dir, const std::string& level, const std::string& console_level) {
  Loggers l;
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  if (!console_level.empty()) console->set_level(spdlog::level::from_str(console_level));
  constexpr std::size_t file_bytes = std::size_t{10} << 20;
  auto file = std::make_shared<spdlog::sinks::rotating_file_sink_mt>((log_dir / "rotaryd.log").string(), file_bytes, 5);
  file->set_level(spdlog::level::from_str(level));
  const std::vector<spdlog::sink_ptr> sinks{console, file};
  auto make = [&](const char* name) {
    // Synchronous: a line is formatted on the calling thread and lands in the file's
    // stdio buffer, with no thread to wake per line (an async logger's queue wakes
    // its worker for every message, which costs more than the formatting).
    auto logger = std::make_shared<spdlog::logger>(name, sinks.begin(), sinks.end());
    // The logger passes what either sink wants; each sink filters to its own level.
    const auto file_level = spdlog::level::from_str(level);
    const auto shown =
        console_level.empty() ? file_level : std::min(file_level, spdlog::level::from_str(console_level));
    logger->set_level(shown);
    logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e%z %^%-5l%$ [%n] %v");
    // Warnings reach the disk at once; the rest within a second (periodic flush).
    logger->flush_on(spdlog::level::warn);
    return logger;
  };
  l.main = make("rotaryd");
  l.http = make("http");
  l.store = make("store");
  l.acquisition = make("acquisition");
  l.flusher =
      std::make_shared<PeriodicFlusher>(std::vector{l.main, l.http, l.store, l.acquisition}, std::chrono::seconds(1));
  return l;
}

}  // namespace rotary::daemon

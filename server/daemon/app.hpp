#pragma once
// rotaryd as a library: main() parses options and calls run_daemon; tests and
// benchmarks can run the whole daemon in-process the same way.
#include <atomic>
#include <functional>

#include "server/daemon/options.hpp"

namespace rotary::daemon {

struct RunHooks {
  // Called once the HTTP port is bound and the daemon is serving.
  std::function<void(std::uint16_t http_port)> on_ready;
  // Set to true to stop the daemon as SIGTERM would (polled a few times a second).
  const std::atomic<bool>* stop_requested = nullptr;
  bool handle_signals = true;
};

// Runs until SIGINT/SIGTERM (or stop_requested); returns the process exit code.
int run_daemon(const DaemonOptions& options, const RunHooks& hooks = {});

}  // namespace rotary::daemon

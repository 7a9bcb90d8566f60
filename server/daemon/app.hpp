#pragma once
// rotaryd as a library: main() parses the options and calls run_daemon, which owns
// and wires every part (store, tokens, router, HTTP server) for the daemon's life.
#include "server/daemon/options.hpp"

namespace rotary::daemon {

// Runs until SIGINT or SIGTERM; returns the process exit code.
int run_daemon(const DaemonOptions& options);

}  // namespace rotary::daemon

// rotaryd: the Rotary daemon.
#include <csignal>
#include <cstdio>

#include "server/daemon/app.hpp"

int main(int argc, char** argv) {
  // Writes to a closed socket must fail with EPIPE, not kill the daemon.
  std::signal(SIGPIPE, SIG_IGN);
  const auto parsed = rotary::daemon::parse_command_line(argc, argv);
  if (!parsed.options) {
    std::fprintf(parsed.exit_code == 0 ? stdout : stderr, "%s\n", parsed.message.c_str());
    return parsed.exit_code;
  }
  return rotary::daemon::run_daemon(*parsed.options);
}

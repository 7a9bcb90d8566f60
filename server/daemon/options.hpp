#pragma once
// rotaryd's command line, and the same keys in an optional --config file
// ("key = value" lines, '#' comments). The command line wins over the file.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rotary::daemon {

struct Endpoint {
  std::string address;
  std::uint16_t port = 0;
};

// "ADDR:PORT", "[v6addr]:PORT"; nullopt with `error` set when malformed.
std::optional<Endpoint> parse_endpoint(const std::string& text, std::string& error);

struct DaemonOptions {
  std::string data_dir = "./var";
  Endpoint http{"127.0.0.1", 8080};
  Endpoint acquisition{"127.0.0.1", 9090};
  std::string log_level = "info";
  std::string console_log_level;  // empty: as log_level; the file keeps log_level
  int io_threads = 2;
  int handler_threads = 0;  // 0: as many as the machine has cores, at least 2
  int shutdown_grace_ms = 10'000;
  int header_timeout_ms = 10'000;  // a request's header must arrive within this
  int idle_timeout_ms = 60'000;    // a kept-alive connection may wait this long for the next request
  int ingest_threads = 2;          // decode, reduce and store rig streams
  int simulation_threads = 1;      // 6-DOF simulations at once
  int max_exports = 8;             // exports streaming at once (each holds a database connection)
  // The rig port's bounds (acquisition/PROTOCOL.md, "Bounds on every connection").
  int max_rigs = 64;
  int rig_hello_timeout_ms = 5'000;
  int rig_min_rate_bytes_s = 256;
  int rig_max_point_mib = 64;
  int rig_max_open_points_mib = 512;
  int raw_retention_days = 0;  // raw sample blocks of finished runs are dropped after this; 0 keeps them
  // The built dashboard served at /; the command line defaults it to the web/dist of
  // the source tree rotaryd was built from.
  std::string web_dir;
  // rotaryd --restore FILE: copy a backup into the (empty) data directory and exit.
  std::optional<std::string> restore;
};

struct ParsedCommandLine {
  std::optional<DaemonOptions> options;  // empty: print `message` and exit with `exit_code`
  std::string message;
  int exit_code = 0;
};

ParsedCommandLine parse_command_line(int argc, const char* const* argv);

}  // namespace rotary::daemon

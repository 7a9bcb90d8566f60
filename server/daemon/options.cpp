#include "server/daemon/options.hpp"

#include <boost/program_options.hpp>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>
#include <thread>

namespace rotary::daemon {

namespace po = boost::program_options;

std::optional<Endpoint> parse_endpoint(const std::string& text, std::string& error) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    error = "'" + text + "' is not ADDR:PORT (for example 127.0.0.1:8080)";
    return std::nullopt;
  }
  std::string address = text.substr(0, colon);
  if (address.front() == '[' && address.back() == ']') address = address.substr(1, address.size() - 2);
  const std::string port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto res = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (res.ec != std::errc{} || res.ptr != port_text.data() + port_text.size() || port > 65535) {
    error = "'" + port_text + "' in '" + text + "' is not a port number (0 to 65535)";
    return std::nullopt;
  }
  return Endpoint{address, static_cast<std::uint16_t>(port)};
}

namespace {

// The keys a --config file may set too, and those only the command line has.
struct OptionSet {
  po::options_description keys{"Options (also valid as 'key = value' in a --config file)"};
  po::options_description cli_only{"Command line only"};
  OptionSet() {
    keys.add_options()                                                                                    //
        ("data-dir", po::value<std::string>(), "data directory: database, logs, tokens (default ./var)")  //
        ("http", po::value<std::string>(),
         "HTTP listen address ADDR:PORT (default 127.0.0.1:8080; port 0 picks one)")  //
        ("acquisition", po::value<std::string>(),
         "acquisition stream listen address ADDR:PORT (default 127.0.0.1:9090)")                             //
        ("log-level", po::value<std::string>(), "trace, debug, info, warn, error or off (default info)")     //
        ("console-log-level", po::value<std::string>(), "level on the console only (default: --log-level)")  //
        ("io-threads", po::value<int>(), "threads running sockets (default 2)")                              //
        ("handler-threads", po::value<int>(),
         "threads running request handlers (default: one per core, at least 2)")                                     //
        ("shutdown-grace-ms", po::value<int>(), "how long in-flight requests may take at shutdown (default 10000)")  //
        ("header-timeout-ms", po::value<int>(), "time allowed for a request header (default 10000)")                 //
        ("idle-timeout-ms", po::value<int>(), "keep-alive connections idle longer are closed (default 60000)")       //
        ("ingest-threads", po::value<int>(), "threads decoding, reducing and storing rig streams (default 2)")       //
        ("simulation-threads", po::value<int>(), "6-DOF simulations run at once (default 1)")                        //
        ("max-exports", po::value<int>(), "exports streaming at once; beyond, 503 with Retry-After (default 8)")     //
        ("max-rigs", po::value<int>(), "authenticated rig connections at once (default 64)")                         //
        ("rig-hello-timeout-ms", po::value<int>(),
         "a rig connection must prove its secret this soon after connecting (default 5000)")  //
        ("rig-min-rate-bytes-s", po::value<int>(),
         "in the middle of a frame or point a rig must send at least this much (default 256)")                  //
        ("rig-max-point-mib", po::value<int>(), "an open point's memory per connection, at most (default 64)")  //
        ("rig-max-open-points-mib", po::value<int>(),
         "all rig connections' open points' memory, at most (default 512)")  //
        ("web-dir", po::value<std::string>(),
         "the built dashboard served at / (default: web/dist of the source tree rotaryd was built from)")  //
        ("raw-retention-days", po::value<int>(),
         "drop the raw sample blocks of runs finished this many days ago (default 0: keep them)");
    cli_only.add_options()                                                   //
        ("config", po::value<std::string>(), "read options from this file")  //
        ("restore", po::value<std::string>(),
         "copy this backup (rotaryctl backup FILE) into the empty --data-dir after checking it, and exit")  //
        ("help,h", "show this help")                                                                        //
        ("version", "show the version");
  }
};

// A value given on the command line or in the file, kept if it is there.
template <class T>
void take(const po::variables_map& vm, const char* key, T& into) {
  if (vm.count(key)) into = vm[key].as<T>();
}

bool known_level(const std::string& level) {
  static const char* levels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  return std::any_of(std::begin(levels), std::end(levels), [&](const char* k) { return level == k; });
}

// The options as given, or the first thing wrong with them.
std::optional<std::string> read_options(const po::variables_map& vm, DaemonOptions& o) {
  std::string error;
  take(vm, "data-dir", o.data_dir);
  if (o.data_dir.empty()) return "--data-dir must not be empty";
  for (auto [key, endpoint] : {std::pair{"http", &o.http}, std::pair{"acquisition", &o.acquisition}}) {
    if (!vm.count(key)) continue;
    auto ep = parse_endpoint(vm[key].as<std::string>(), error);
    if (!ep) return "--" + std::string(key) + ": " + error;
    *endpoint = *ep;
  }
  take(vm, "log-level", o.log_level);
  if (!known_level(o.log_level)) {
    return "--log-level: '" + o.log_level + "' is not one of trace, debug, info, warn, error, off";
  }
  take(vm, "console-log-level", o.console_log_level);
  if (!o.console_log_level.empty() && !known_level(o.console_log_level)) {
    return "--console-log-level: '" + o.console_log_level + "' is not one of trace, debug, info, warn, error, off";
  }
  take(vm, "io-threads", o.io_threads);
  take(vm, "handler-threads", o.handler_threads);
  take(vm, "shutdown-grace-ms", o.shutdown_grace_ms);
  take(vm, "header-timeout-ms", o.header_timeout_ms);
  take(vm, "idle-timeout-ms", o.idle_timeout_ms);
  take(vm, "ingest-threads", o.ingest_threads);
  take(vm, "simulation-threads", o.simulation_threads);
  take(vm, "max-exports", o.max_exports);
  take(vm, "max-rigs", o.max_rigs);
  take(vm, "rig-hello-timeout-ms", o.rig_hello_timeout_ms);
  take(vm, "rig-min-rate-bytes-s", o.rig_min_rate_bytes_s);
  take(vm, "rig-max-point-mib", o.rig_max_point_mib);
  take(vm, "rig-max-open-points-mib", o.rig_max_open_points_mib);
  take(vm, "web-dir", o.web_dir);
  take(vm, "raw-retention-days", o.raw_retention_days);
  return std::nullopt;
}

// Ranges; the handler pool defaults to the machine's cores.
std::optional<std::string> check_ranges(DaemonOptions& o) {
  if (o.ingest_threads < 1 || o.ingest_threads > 64) return "--ingest-threads must be 1 to 64";
  if (o.simulation_threads < 1 || o.simulation_threads > 64) return "--simulation-threads must be 1 to 64";
  if (o.max_exports < 1 || o.max_exports > 1024) return "--max-exports must be 1 to 1024";
  if (o.max_rigs < 1 || o.max_rigs > 1024) return "--max-rigs must be 1 to 1024";
  if (o.rig_hello_timeout_ms < 100 || o.rig_hello_timeout_ms > 600'000) {
    return "--rig-hello-timeout-ms must be 100 to 600000";
  }
  if (o.rig_min_rate_bytes_s < 0) return "--rig-min-rate-bytes-s must not be negative";
  if (o.rig_max_point_mib < 1 || o.rig_max_open_points_mib < o.rig_max_point_mib) {
    return "--rig-max-point-mib must be at least 1 and --rig-max-open-points-mib at least as large";
  }
  if (o.raw_retention_days < 0) return "--raw-retention-days must be 0 (keep) or a number of days";
  if (o.header_timeout_ms < 1) return "--header-timeout-ms must be positive";
  if (o.idle_timeout_ms < 1) return "--idle-timeout-ms must be positive";
  if (o.io_threads < 1 || o.io_threads > 64) return "--io-threads must be 1 to 64";
  if (o.handler_threads == 0) o.handler_threads = std::max(2, static_cast<int>(std::thread::hardware_concurrency()));
  if (o.handler_threads < 1 || o.handler_threads > 256) return "--handler-threads must be 1 to 256";
  if (o.shutdown_grace_ms < 0) return "--shutdown-grace-ms must not be negative";
  return std::nullopt;
}

ParsedCommandLine failed(const std::string& message) {
  ParsedCommandLine out;
  out.message = "rotaryd: " + message;
  out.exit_code = 2;
  return out;
}

}  // namespace

ParsedCommandLine parse_command_line(int argc, const char* const* argv) {
  const OptionSet set;
  po::options_description all;
  all.add(set.keys).add(set.cli_only);
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, all), vm);
    if (vm.count("config")) {
      const std::string path = vm["config"].as<std::string>();
      std::ifstream in(path);
      if (!in) return failed("cannot read config file '" + path + "'");
      po::store(po::parse_config_file(in, set.keys), vm);
    }
    po::notify(vm);
  } catch (const po::error& e) {
    return failed(std::string(e.what()) + "\nTry 'rotaryd --help'.");
  }
  ParsedCommandLine out;
  if (vm.count("help")) {
    std::ostringstream s;
    s << "Usage: rotaryd [options]\n\nThe Rotary rotary-balance acquisition and spin-analysis daemon.\n\n"
      << set.keys << "\n"
      << set.cli_only;
    out.message = s.str();
    return out;
  }
  if (vm.count("version")) {
    out.message = "rotaryd " ROTARY_VERSION;
    return out;
  }
  DaemonOptions o;
  o.web_dir = ROTARY_DEFAULT_WEB_DIR;
  if (const auto error = read_options(vm, o)) return failed(*error);
  if (const auto error = check_ranges(o)) return failed(*error);
  if (vm.count("restore")) o.restore = vm["restore"].as<std::string>();
  out.options = o;
  return out;
}

}  // namespace rotary::daemon

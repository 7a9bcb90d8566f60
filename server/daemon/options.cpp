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

ParsedCommandLine parse_command_line(int argc, const char* const* argv) {
  ParsedCommandLine out;
  po::options_description keys("Options (also valid as 'key = value' in a --config file)");
  keys.add_options()                                                                                                  //
      ("data-dir", po::value<std::string>(), "data directory: database, logs, tokens (default ./var)")                //
      ("http", po::value<std::string>(), "HTTP listen address ADDR:PORT (default 127.0.0.1:8080; port 0 picks one)")  //
      ("acquisition", po::value<std::string>(),
       "acquisition stream listen address ADDR:PORT (default 127.0.0.1:9090)")                                       //
      ("log-level", po::value<std::string>(), "trace, debug, info, warn, error or off (default info)")               //
      ("console-log-level", po::value<std::string>(), "level on the console only (default: --log-level)")            //
      ("io-threads", po::value<int>(), "threads running sockets (default 2)")                                        //
      ("handler-threads", po::value<int>(), "threads running request handlers (default: one per core, at least 2)")  //
      ("shutdown-grace-ms", po::value<int>(), "how long in-flight requests may take at shutdown (default 10000)")    //
      ("header-timeout-ms", po::value<int>(), "time allowed for a request header (default 10000)")                   //
      ("idle-timeout-ms", po::value<int>(), "keep-alive connections idle longer are closed (default 60000)")         //
      ("ingest-threads", po::value<int>(), "threads decoding, reducing and storing rig streams (default 2)")         //
      ("simulation-threads", po::value<int>(), "6-DOF simulations run at once (default 1)")                          //
      ("web-dir", po::value<std::string>(),
       "the built dashboard served at / (default: web/dist of the source tree rotaryd was built from)")  //
      ("raw-retention-days", po::value<int>(),
       "drop the raw sample blocks of runs finished this many days ago (default 0: keep them)");
  po::options_description cli_only("Command line only");
  cli_only.add_options()                                                   //
      ("config", po::value<std::string>(), "read options from this file")  //
      ("help,h", "show this help")                                         //
      ("version", "show the version");
  po::options_description all;
  all.add(keys).add(cli_only);

  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, all), vm);
    if (vm.count("config")) {
      const std::string path = vm["config"].as<std::string>();
      std::ifstream in(path);
      if (!in) {
        out.message = "rotaryd: cannot read config file '" + path + "'";
        out.exit_code = 2;
        return out;
      }
      po::store(po::parse_config_file(in, keys), vm);
    }
    po::notify(vm);
  } catch (const po::error& e) {
    out.message = std::string("rotaryd: ") + e.what() + "\nTry 'rotaryd --help'.";
    out.exit_code = 2;
    return out;
  }
  if (vm.count("help")) {
    std::ostringstream s;
    s << "Usage: rotaryd [options]\n\nThe Rotary rotary-balance acquisition and spin-analysis daemon.\n\n"
      << keys << "\n"
      << cli_only;
    out.message = s.str();
    return out;
  }
  if (vm.count("version")) {
    out.message = "rotaryd " ROTARY_VERSION;
    return out;
  }
  DaemonOptions o;
  o.web_dir = ROTARY_DEFAULT_WEB_DIR;
  std::string error;
  auto fail = [&](const std::string& msg) {
    out.message = "rotaryd: " + msg;
    out.exit_code = 2;
    return out;
  };
  if (vm.count("data-dir")) o.data_dir = vm["data-dir"].as<std::string>();
  if (o.data_dir.empty()) return fail("--data-dir must not be empty");
  if (vm.count("http")) {
    auto ep = parse_endpoint(vm["http"].as<std::string>(), error);
    if (!ep) return fail("--http: " + error);
    o.http = *ep;
  }
  if (vm.count("acquisition")) {
    auto ep = parse_endpoint(vm["acquisition"].as<std::string>(), error);
    if (!ep) return fail("--acquisition: " + error);
    o.acquisition = *ep;
  }
  static const char* levels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  const auto known_level = [&](const std::string& l) {
    return std::any_of(std::begin(levels), std::end(levels), [&](const char* k) { return l == k; });
  };
  if (vm.count("log-level")) {
    o.log_level = vm["log-level"].as<std::string>();
    if (!known_level(o.log_level)) {
      return fail("--log-level: '" + o.log_level + "' is not one of trace, debug, info, warn, error, off");
    }
  }
  if (vm.count("console-log-level")) {
    o.console_log_level = vm["console-log-level"].as<std::string>();
    if (!known_level(o.console_log_level)) {
      return fail("--console-log-level: '" + o.console_log_level +
                  "' is not one of trace, debug, info, warn, error, off");
    }
  }
  if (vm.count("io-threads")) o.io_threads = vm["io-threads"].as<int>();
  if (vm.count("handler-threads")) o.handler_threads = vm["handler-threads"].as<int>();
  if (vm.count("shutdown-grace-ms")) o.shutdown_grace_ms = vm["shutdown-grace-ms"].as<int>();
  if (vm.count("header-timeout-ms")) o.header_timeout_ms = vm["header-timeout-ms"].as<int>();
  if (vm.count("idle-timeout-ms")) o.idle_timeout_ms = vm["idle-timeout-ms"].as<int>();
  if (vm.count("ingest-threads")) o.ingest_threads = vm["ingest-threads"].as<int>();
  if (vm.count("simulation-threads")) o.simulation_threads = vm["simulation-threads"].as<int>();
  if (vm.count("web-dir")) o.web_dir = vm["web-dir"].as<std::string>();
  if (vm.count("raw-retention-days")) o.raw_retention_days = vm["raw-retention-days"].as<int>();
  if (o.ingest_threads < 1 || o.ingest_threads > 64) return fail("--ingest-threads must be 1 to 64");
  if (o.simulation_threads < 1 || o.simulation_threads > 64) return fail("--simulation-threads must be 1 to 64");
  if (o.raw_retention_days < 0) return fail("--raw-retention-days must be 0 (keep) or a number of days");
  if (o.header_timeout_ms < 1) return fail("--header-timeout-ms must be positive");
  if (o.idle_timeout_ms < 1) return fail("--idle-timeout-ms must be positive");
  if (o.io_threads < 1 || o.io_threads > 64) return fail("--io-threads must be 1 to 64");
  if (o.handler_threads == 0) o.handler_threads = std::max(2, static_cast<int>(std::thread::hardware_concurrency()));
  if (o.handler_threads < 1 || o.handler_threads > 256) return fail("--handler-threads must be 1 to 256");
  if (o.shutdown_grace_ms < 0) return fail("--shutdown-grace-ms must not be negative");
  out.options = o;
  return out;
}

}  // namespace rotary::daemon

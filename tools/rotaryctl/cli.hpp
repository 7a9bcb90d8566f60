#pragma once
// rotaryctl's shared pieces: global options, the connection, output and errors.
#include <boost/json/array.hpp>
#include <boost/json/object.hpp>
#include <boost/json/value.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/client/http_client.hpp"

namespace rotary::ctl {

// A failure to report: message to stderr, then exit with `code`.
class CliError : public std::runtime_error {
 public:
  CliError(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  [[nodiscard]] int code() const { return code_; }

 private:
  int code_;
};

inline constexpr int exit_usage = 2;
inline constexpr int exit_api = 1;
inline constexpr int exit_connection = 3;

struct GlobalOptions {
  std::string url;       // --url, ROTARY_URL, DATA_DIR/rotaryd.port, http://127.0.0.1:8080
  std::string data_dir;  // --data-dir: where to find rotaryd.port and tokens.json
  std::string token;     // --token, ROTARY_TOKEN, --token-file
  std::string token_file;
  std::string role;   // picks a token out of a tokens.json file
  bool json = false;  // print the server's JSON instead of tables
};

// The arguments left after the global options, with helpers to take flags.
class Args {
 public:
  explicit Args(std::vector<std::string> args) : args_(std::move(args)) {}
  std::optional<std::string> take_flag(const std::string& name);  // "--name VALUE" or "--name=VALUE"
  bool take_switch(const std::string& name);
  std::string take_positional(const std::string& what);  // required
  std::optional<std::string> take_optional_positional();
  std::vector<std::string> take_rest();
  void finish() const;  // rejects anything left over
  [[nodiscard]] bool empty() const { return args_.empty(); }

 private:
  std::vector<std::string> args_;
};

class Session {
 public:
  Session(GlobalOptions options, const std::string& needed_role);
  // Sends a request; a non-2xx answer becomes a CliError carrying the problem detail.
  boost::json::value call(const std::string& method, const std::string& target, const std::string& body = {},
                          const std::string& content_type = {});
  client::HttpResponse raw(const std::string& method, const std::string& target, const std::string& body = {},
                           const std::string& content_type = {});
  [[nodiscard]] const GlobalOptions& options() const { return options_; }
  client::HttpClient& http() { return client_; }

 private:
  GlobalOptions options_;
  client::HttpClient client_;
};

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& content);
void print_json(const boost::json::value& v);
// Left-aligned columns; the first row is the header.
void print_table(const std::vector<std::vector<std::string>>& rows);
std::string num(const boost::json::value& v, int precision = 4);
std::string url_encode(std::string_view s);  // for a query parameter value
CliError api_error(const client::HttpResponse& r);

int run_command(GlobalOptions options, Args args, const std::string& command);
int runs_cmd(const GlobalOptions& options, Args& args, const std::string& sub);
int export_cmd(Session& s, Args& a);
int simulate_cmd(const GlobalOptions& options, Args& a);
// "3,4,7" → [3, 4, 7] (a usage error naming `flag` otherwise).
boost::json::array id_list(const std::string& spec, const std::string& flag);
// --aero-datasets ID,ID | --aero-configuration ID [--oscillation-tables ID,ID] as a
// request's "aero" (none: the GTM database).
std::optional<boost::json::object> aero_from_flags(Args& a, const std::string& command);
int simulations_cmd(const GlobalOptions& options, Args& a, const std::string& sub);
int oscillation_cmd(const GlobalOptions& options, Args& a, const std::string& sub);
int configuration_cmd(const GlobalOptions& options, Args& args, const std::string& sub);
int rigs_cmd(const GlobalOptions& options, Args& args, const std::string& sub);
int predictions_cmd(const GlobalOptions& options, Args& args);
int trainer_cmd(const GlobalOptions& options, Args& args, const std::string& sub);

}  // namespace rotary::ctl

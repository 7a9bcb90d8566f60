#include "tools/rotaryctl/cli.hpp"

#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

namespace rotary::ctl {

std::optional<std::string> Args::take_flag(const std::string& name) {
  for (std::size_t i = 0; i < args_.size(); ++i) {
    if (args_[i] == name) {
      if (i + 1 >= args_.size()) throw CliError(exit_usage, name + " needs a value");
      std::string v = args_[i + 1];
      args_.erase(args_.begin() + static_cast<std::ptrdiff_t>(i), args_.begin() + static_cast<std::ptrdiff_t>(i) + 2);
      return v;
    }
    if (args_[i].starts_with(name + "=")) {
      std::string v = args_[i].substr(name.size() + 1);
      args_.erase(args_.begin() + static_cast<std::ptrdiff_t>(i));
      return v;
    }
  }
  return std::nullopt;
}

bool Args::take_switch(const std::string& name) {
  const auto it = std::find(args_.begin(), args_.end(), name);
  if (it == args_.end()) return false;
  args_.erase(it);
  return true;
}

std::optional<std::string> Args::take_optional_positional() {
  for (std::size_t i = 0; i < args_.size(); ++i) {
    if (!args_[i].starts_with("--")) {
      std::string v = args_[i];
      args_.erase(args_.begin() + static_cast<std::ptrdiff_t>(i));
      return v;
    }
  }
  return std::nullopt;
}

std::string Args::take_positional(const std::string& what) {
  auto v = take_optional_positional();
  if (!v) throw CliError(exit_usage, "missing " + what);
  return *v;
}

std::vector<std::string> Args::take_rest() {
  std::vector<std::string> rest;
  while (auto v = take_optional_positional()) rest.push_back(*v);
  return rest;
}

void Args::finish() const {
  if (!args_.empty()) throw CliError(exit_usage, "unexpected argument '" + args_.front() + "'");
}

namespace {

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.erase(s.begin());
  return s;
}

// Fills in the URL and token from the data directory and environment where not given.
GlobalOptions resolve(GlobalOptions o, const std::string& needed_role) {
  if (o.url.empty()) {
    if (const char* env = std::getenv("ROTARY_URL"); env != nullptr && *env != '\0') o.url = env;
  }
  if (o.url.empty() && !o.data_dir.empty()) {
    std::ifstream port_file(o.data_dir + "/rotaryd.port");
    std::string port;
    if (port_file >> port) o.url = "http://127.0.0.1:" + port;
  }
  if (o.url.empty()) o.url = "http://127.0.0.1:8080";
  if (o.token.empty()) {
    if (const char* env = std::getenv("ROTARY_TOKEN"); env != nullptr && *env != '\0') o.token = env;
  }
  if (o.token.empty() && o.token_file.empty() && !o.data_dir.empty()) o.token_file = o.data_dir + "/tokens.json";
  if (o.token.empty() && !o.token_file.empty()) {
    const std::string text = trim(read_file(o.token_file));
    if (text.starts_with("{")) {
      boost::system::error_code ec;
      const auto v = boost::json::parse(text, ec);
      const std::string role = o.role.empty() ? needed_role : o.role;
      const auto* obj = v.if_object();
      const auto* tok = obj != nullptr ? obj->if_contains(role) : nullptr;
      if (ec || tok == nullptr || !tok->is_string()) {
        throw CliError(exit_usage, o.token_file + " has no '" + role + "' token");
      }
      o.token = std::string(tok->get_string());
    } else {
      o.token = text;
    }
  }
  return o;
}

}  // namespace

Session::Session(GlobalOptions options, const std::string& needed_role)
    : options_(resolve(std::move(options), needed_role)), client_(options_.url) {
  if (!options_.token.empty()) client_.set_bearer_token(options_.token);
}

CliError api_error(const client::HttpResponse& r) {
  std::string msg = "HTTP " + std::to_string(r.status);
  boost::system::error_code ec;
  const auto v = boost::json::parse(r.body, ec);
  if (!ec && v.is_object()) {
    const auto& o = v.get_object();
    if (const auto* t = o.if_contains("title"); t && t->is_string()) msg += " " + std::string(t->get_string());
    if (const auto* d = o.if_contains("detail"); d && d->is_string()) msg += ": " + std::string(d->get_string());
  } else if (!r.body.empty()) {
    msg += ": " + r.body.substr(0, 200);
  }
  return CliError(exit_api, msg);
}

client::HttpResponse Session::raw(const std::string& method, const std::string& target, const std::string& body,
                                  const std::string& content_type) {
  try {
    return client_.request(method, target, body, content_type);
  } catch (const client::ConnectionError& e) {
    throw CliError(exit_connection, std::string(e.what()) + " (is rotaryd running? see --url / --data-dir)");
  }
}

boost::json::value Session::call(const std::string& method, const std::string& target, const std::string& body,
                                 const std::string& content_type) {
  const auto r = raw(method, target, body, content_type);
  if (r.status < 200 || r.status >= 300) throw api_error(r);
  if (r.body.empty()) return nullptr;
  boost::system::error_code ec;
  auto v = boost::json::parse(r.body, ec);
  if (ec) throw CliError(exit_api, "the server's answer is not JSON: " + ec.message());
  return v;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CliError(exit_usage, "cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out || !out.write(content.data(), static_cast<std::streamsize>(content.size()))) {
    throw CliError(exit_usage, "cannot write " + path);
  }
}

void print_json(const boost::json::value& v) { std::cout << boost::json::serialize(v) << "\n"; }

void print_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& r : rows) {
    if (width.size() < r.size()) width.resize(r.size(), 0);
    for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
  }
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i) {
      line += r[i];
      if (i + 1 < r.size()) line += std::string(width[i] - r[i].size() + 2, ' ');
    }
    std::cout << line << "\n";
  }
}

std::string url_encode(std::string_view s) {
  static constexpr char hex[] = "0123456789ABCDEF";
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += ch;
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 0xF];
    }
  }
  return out;
}

std::string num(const boost::json::value& v, int precision) {
  if (v.is_null()) return "-";
  if (v.is_int64()) return std::to_string(v.get_int64());
  if (v.is_uint64()) return std::to_string(v.get_uint64());
  if (!v.is_double()) return boost::json::serialize(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v.get_double());
  return buf;
}

}  // namespace rotary::ctl

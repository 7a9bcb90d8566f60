// rotaryctl commands of the acquisition: configurations, runs (start, watch, abort,
// resume, reduce again) and rigs.
#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <set>
#include <sstream>

#include "tools/rotaryctl/cli.hpp"

namespace rotary::ctl {
namespace {

namespace json = boost::json;

std::string text(const json::value& v) { return v.is_string() ? std::string(v.get_string()) : num(v); }

// "0,10,20" or "0:60:5" (first:last:step, both ends included).
json::array number_list(const std::string& flag, const std::string& spec) {
  json::array out;
  const auto fail = [&] {
    return CliError(exit_usage, flag + ": '" + spec + "' is neither 0,10,20 nor first:last:step");
  };
  if (spec.find(':') != std::string::npos) {
    double a = 0, b = 0, step = 0;
    char c1 = 0, c2 = 0;
    std::istringstream in(spec);
    if (!(in >> a >> c1 >> b >> c2 >> step) || c1 != ':' || c2 != ':' || step <= 0 || b < a) throw fail();
    const auto n = static_cast<long>(std::floor((b - a) / step + 1e-9));
    if (n > 1000) throw fail();
    // a + i·step to 1e-9: -0.3:0.3:0.1 must give Ω̄ 0, not 5.55e-17 (a "rotating"
    // point too slow to turn once) and 0.3, not 0.30000000000000004.
    for (long i = 0; i <= n; ++i) out.emplace_back(std::round((a + static_cast<double>(i) * step) * 1e9) / 1e9);
    return out;
  }
  std::istringstream in(spec);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      throw fail();
    }
    if (used != item.size()) throw fail();
    out.emplace_back(v);
  }
  if (out.empty()) throw fail();
  return out;
}

const std::set<std::string> terminal_states{"completed", "aborted", "interrupted", "failed"};

std::string bar(std::int64_t done, std::int64_t total) {
  constexpr int width = 24;
  const int filled = total > 0 ? static_cast<int>(width * done / total) : 0;
  return "[" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(width - filled), '.') + "]";
}

void print_point(const json::object& p) {
  std::ostringstream line;
  line << "run " << num(p.at("run_id")) << " "
       << bar(p.at("points_done").to_number<std::int64_t>(), p.at("points_total").to_number<std::int64_t>()) << " "
       << num(p.at("points_done")) << "/" << num(p.at("points_total")) << "  " << text(p.at("kind"));
  if (p.at("kind") != "zero") {
    line << "  α " << num(p.at("alpha_deg"), 3) << "  β " << num(p.at("beta_deg"), 3) << "  Ω̄ "
         << num(p.at("omega_b_2v"), 3);
  }
  if (p.contains("CL")) {
    line << "  CL " << num(p.at("CL"), 4) << "  CD " << num(p.at("CD"), 4) << "  Cm " << num(p.at("Cm"), 4) << "  Cn "
         << num(p.at("Cn"), 4);
  }
  // Every point of a running run is measured against its opening zero until the
  // closing zero comes (then all are reduced again, said by a line of its own):
  // that flag on each line would say nothing.
  std::string flags;
  for (const auto& f : p.at("flags").as_array()) {
    if (f == "no_closing_zero") continue;
    flags += (flags.empty() ? "" : ",") + std::string(f.as_string());
  }
  if (!flags.empty()) line << "  [" << flags << "]";
  std::cout << line.str() << std::endl;
}

// Follows a run on /api/v1/events until it ends; a line per point.
int watch(Session& s, const std::string& id) {
  auto run = s.call("GET", "/api/v1/runs/" + id);
  std::string state(run.at("state").as_string());
  std::cout << "run " << id << ": " << state << ", " << num(run.at("points_done")) << "/" << num(run.at("points_total"))
            << " points" << std::endl;
  if (terminal_states.contains(state)) return state == "completed" ? 0 : 1;
  const std::string since = num(run.at("events_after"));
  const std::string dataset = run.at("dataset_id").is_null() ? "" : num(run.at("dataset_id"));
  std::string pending;
  std::string result;
  std::string last_modes;
  const auto on_event = [&](const std::string& type, const std::string& data) {
    boost::system::error_code ec;
    const auto v = json::parse(data, ec);
    if (ec || !v.is_object()) return true;
    const auto& o = v.get_object();
    if (type == "point" && o.contains("run_id") && num(o.at("run_id")) == id) print_point(o);
    if (type == "reduced" && o.contains("run_id") && num(o.at("run_id")) == id) {
      std::cout << "run " << id << ": closing zero measured, " << num(o.at("points_reduced"))
                << " points reduced again against the zero interpolated between the opening and closing zeros"
                << std::endl;
    }
    // The live prediction of the run's dataset: a line whenever its modes change.
    if (type == "prediction" && !dataset.empty() && num(o.at("dataset_id")) == dataset) {
      std::string modes;
      for (const auto& m : o.at("modes").as_array()) {
        modes += "  " + text(m.at("direction")) + (m.at("stable").as_bool() ? " stable" : " unstable") + " α " +
                 num(m.at("alpha_deg"), 3) + " Ω̄ " + num(m.at("omega_b_2v"), 3);
      }
      if (modes.empty()) modes = "  none";
      if (modes != last_modes) {
        std::cout << "run " << id << " predicted spins (" << num(o.at("points_used")) << " points):" << modes
                  << std::endl;
        last_modes = modes;
      }
    }
    if (type == "run" && num(o.at("id")) == id) {
      const std::string st(o.at("state").as_string());
      if (st != state)
        std::cout << "run " << id << ": " << st << (o.at("message") != "" ? " — " + text(o.at("message")) : "")
                  << std::endl;
      state = st;
      if (terminal_states.contains(st)) {
        result = st;
        return false;
      }
    }
    return true;
  };
  const int status = s.http().stream("/api/v1/events?since=" + since, [&](std::string_view chunk) {
    pending.append(chunk);
    for (std::size_t end; (end = pending.find("\n\n")) != std::string::npos;) {
      const std::string block = pending.substr(0, end);
      pending.erase(0, end + 2);
      std::string type = "message";
      std::string data;
      std::istringstream lines(block);
      for (std::string l; std::getline(lines, l);) {
        if (l.rfind("event: ", 0) == 0) type = l.substr(7);
        if (l.rfind("data: ", 0) == 0) data += l.substr(6);
      }
      if (!data.empty() && !on_event(type, data)) return false;
    }
    return true;
  });
  if (status != 200) throw CliError(exit_api, "GET /api/v1/events answered " + std::to_string(status));
  if (result.empty()) {
    // The stream ended first (this client fell behind, or rotaryd stops): say where the run is.
    run = s.call("GET", "/api/v1/runs/" + id);
    result = std::string(run.at("state").as_string());
    std::cout << "run " << id << ": " << result << " (event stream ended)" << std::endl;
  }
  return result == "completed" ? 0 : 1;
}

int runs_start(Session& s, Args& a) {
  json::object body;
  if (const auto file = a.take_flag("--file")) {
    body = json::parse(read_file(*file)).as_object();
  }
  if (auto v = a.take_flag("--configuration")) body["configuration_id"] = std::stoll(*v);
  if (auto v = a.take_flag("--kind")) body["kind"] = *v;
  json::object controls;
  if (auto v = a.take_flag("--de")) controls["de_deg"] = std::stod(*v);
  if (auto v = a.take_flag("--da")) controls["da_deg"] = std::stod(*v);
  if (auto v = a.take_flag("--dr")) controls["dr_deg"] = std::stod(*v);
  if (!controls.empty()) body["controls"] = controls;
  json::object matrix = body.contains("matrix") ? body["matrix"].as_object() : json::object{};
  if (auto v = a.take_flag("--alpha")) matrix["alpha_deg"] = number_list("--alpha", *v);
  if (auto v = a.take_flag("--beta")) matrix["beta_deg"] = number_list("--beta", *v);
  if (auto v = a.take_flag("--rate")) matrix["omega_b_2v"] = number_list("--rate", *v);
  body["matrix"] = matrix;
  if (auto v = a.take_flag("--revolutions")) body["revolutions"] = std::stoll(*v);
  if (auto v = a.take_flag("--sample-rate")) body["sample_rate_hz"] = std::stod(*v);
  if (auto v = a.take_flag("--velocity")) body["tunnel"] = {{"velocity_m_s", std::stod(*v)}};
  if (auto v = a.take_flag("--source")) body["source"] = *v;
  if (auto v = a.take_flag("--rig")) body["rig"] = *v;
  if (auto v = a.take_flag("--seed")) body["seed"] = std::stoll(*v);
  if (auto v = a.take_flag("--truth")) {
    if (v->rfind("dataset:", 0) == 0) {
      body["truth"] = {{"dataset_id", std::stoll(v->substr(8))}};
    } else {
      body["truth"] = {{"model", *v}};
    }
  }
  if (auto v = a.take_flag("--pace")) body["pace"] = *v;
  const bool follow = a.take_switch("--watch");
  a.finish();
  const auto r = s.call("POST", "/api/v1/runs", json::serialize(body), "application/json");
  const std::string id = num(r.at("id"));
  if (s.options().json && !follow) return print_json(r), 0;
  std::cout << "run " << id << " queued" << std::endl;
  return follow ? watch(s, id) : 0;
}

int runs_list(Session& s, Args& a) {
  const auto state = a.take_flag("--state");
  a.finish();
  const auto v = s.call("GET", "/api/v1/runs" + (state ? "?state=" + url_encode(*state) : std::string()));
  if (s.options().json) return print_json(v), 0;
  std::vector<std::vector<std::string>> rows{
      {"ID", "CONFIG", "KIND", "STATE", "POINTS", "SOURCE", "RIG", "DATASET", "CONTROLS", "MESSAGE"}};
  for (const auto& r : v.at("runs").as_array()) {
    const auto& c = r.at("controls");
    rows.push_back({num(r.at("id")), num(r.at("configuration_id")), text(r.at("kind")), text(r.at("state")),
                    num(r.at("points_done")) + "/" + num(r.at("points_total")), text(r.at("source")), text(r.at("rig")),
                    r.at("dataset_id").is_null() ? "-" : num(r.at("dataset_id")),
                    num(c.at("de_deg")) + "/" + num(c.at("da_deg")) + "/" + num(c.at("dr_deg")),
                    text(r.at("message"))});
  }
  print_table(rows);
  return 0;
}

int runs_points(Session& s, Args& a) {
  const std::string id = a.take_positional("run id");
  a.finish();
  const auto v = s.call("GET", "/api/v1/runs/" + id + "/points");
  if (s.options().json) return print_json(v), 0;
  std::vector<std::vector<std::string>> rows{
      {"SEQ", "KIND", "ALPHA", "BETA", "RATE", "SLICES", "SAMPLES", "Q_PA", "FLAGS", "TEST_POINT"}};
  for (const auto& p : v.at("points").as_array()) {
    std::string flags;
    for (const auto& f : p.at("flags").as_array()) flags += (flags.empty() ? "" : ",") + std::string(f.as_string());
    rows.push_back({num(p.at("seq")), text(p.at("kind")), num(p.at("alpha_deg")), num(p.at("beta_deg")),
                    num(p.at("omega_b_2v")), num(p.at("slices")), num(p.at("samples")), num(p.at("q_pa"), 5),
                    flags.empty() ? "-" : flags, p.at("test_point_id").is_null() ? "-" : num(p.at("test_point_id"))});
  }
  print_table(rows);
  return 0;
}

}  // namespace

int runs_cmd(const GlobalOptions& options, Args& a, const std::string& sub) {
  if (sub == "start") {
    Session s(options, "operator");
    return runs_start(s, a);
  }
  if (sub == "abort" || sub == "resume" || sub == "reduce") {
    Session s(options, "operator");
    const std::string id = a.take_positional("run id");
    const bool follow = sub == "resume" && a.take_switch("--watch");
    a.finish();
    const auto v = s.call("POST", "/api/v1/runs/" + id + "/" + sub);
    if (s.options().json) return print_json(v), 0;
    if (sub == "reduce") {
      std::cout << "run " << id << ": " << num(v.at("points_reduced")) << " points reduced again, "
                << num(v.at("points_without_raw")) << " kept as they were (no raw blocks), "
                << num(v.at("points_flagged")) << " flagged\n";
      return 0;
    }
    std::cout << "run " << id << ": " << text(v.at("state")) << " at point " << num(v.at("points_done")) << "/"
              << num(v.at("points_total")) << "\n";
    return follow ? watch(s, id) : 0;
  }
  Session s(options, "engineer");
  if (sub == "list") return runs_list(s, a);
  if (sub == "points") return runs_points(s, a);
  if (sub == "watch") {
    const std::string id = a.take_positional("run id");
    a.finish();
    return watch(s, id);
  }
  if (sub == "show") {
    const std::string id = a.take_positional("run id");
    a.finish();
    print_json(s.call("GET", "/api/v1/runs/" + id));
    return 0;
  }
  throw CliError(exit_usage, "runs list|show ID|points ID|start ...|watch ID|abort ID|resume ID|reduce ID");
}

int configuration_cmd(const GlobalOptions& options, Args& a, const std::string& sub) {
  if (sub == "add") {
    Session s(options, "operator");
    const auto aircraft = a.take_flag("--aircraft");
    if (!aircraft)
      throw CliError(exit_usage, "configuration add --aircraft ID NAME [--components B,W,H,V] [--model FILE]");
    const auto components = a.take_flag("--components");
    const auto model = a.take_flag("--model");
    const std::string name = a.take_positional("configuration name");
    a.finish();
    json::object body{{"name", name}};
    if (components) {
      json::array c;
      std::istringstream in(*components);
      for (std::string item; std::getline(in, item, ',');) c.emplace_back(item);
      body["components"] = c;
    }
    if (model) body["model"] = json::parse(read_file(*model));
    const auto v =
        s.call("POST", "/api/v1/aircraft/" + *aircraft + "/configurations", json::serialize(body), "application/json");
    if (s.options().json) return print_json(v), 0;
    std::cout << "configuration " << num(v.at("id")) << " created: " << name << "\n";
    return 0;
  }
  if (sub == "show") {
    Session s(options, "engineer");
    const std::string id = a.take_positional("configuration id");
    a.finish();
    print_json(s.call("GET", "/api/v1/configurations/" + id));
    return 0;
  }
  throw CliError(exit_usage, "configuration add --aircraft ID NAME | show ID");
}

// The secret goes to a file only its owner can read (or to stdout without one).
void keep_secret(const std::string& secret, const std::optional<std::string>& file) {
  if (!file) {
    std::cout << secret << "\n";
    return;
  }
  const int fd = ::open(file->c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw CliError(exit_usage, "cannot write " + *file + ": " + std::strerror(errno));
  const std::string line = secret + "\n";
  const bool ok = ::fchmod(fd, 0600) == 0 && ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::close(fd);
  if (!ok) throw CliError(exit_usage, "cannot write " + *file + ": " + std::strerror(errno));
}

int register_rig(const GlobalOptions& options, Args& a, bool new_secret) {
  Session s(options, "admin");
  const std::string rig = a.take_positional("rig id");
  const auto file = a.take_flag("--secret-file");
  a.finish();
  const auto v = new_secret ? s.call("POST", "/api/v1/rigs/" + rig + "/secret")
                            : s.call("POST", "/api/v1/rigs", boost::json::serialize(boost::json::object{{"id", rig}}),
                                     "application/json");
  keep_secret(text(v.at("secret")), file);
  if (file) {
    std::cout << "rig " << rig << (new_secret ? ": new secret" : ": registered") << " in " << *file
              << " (mode 0600; rotary-rig-sim --secret-file " << *file << ")\n";
  }
  return 0;
}

int rigs_cmd(const GlobalOptions& options, Args& a, const std::string& sub) {
  if (sub == "register" || sub == "secret") return register_rig(options, a, sub == "secret");
  if (sub == "calibrate") {
    Session s(options, "operator");
    const std::string rig = a.take_positional("rig id");
    const std::string file = a.take_positional("calibration JSON file");
    a.finish();
    const auto v = s.call("PUT", "/api/v1/rigs/" + rig + "/calibration", read_file(file), "application/json");
    if (s.options().json) return print_json(v), 0;
    std::cout << "rig " << rig << ": calibration replaced (" << text(v.at("updated_at")) << ")\n";
    return 0;
  }
  Session s(options, "engineer");
  a.finish();
  const auto v = s.call("GET", "/api/v1/rigs");
  if (s.options().json || sub == "show") return print_json(v), 0;
  std::vector<std::vector<std::string>> rows{{"RIG", "REGISTERED", "SATURATION_MV_V", "UPDATED"}};
  for (const auto& r : v.at("rigs").as_array()) {
    const auto& set = r.at("secret_set_at");
    rows.push_back(
        {text(r.at("id")), set.is_null() ? "no" : text(set), num(r.at("saturation_mv_v")), text(r.at("updated_at"))});
  }
  print_table(rows);
  return 0;
}

}  // namespace rotary::ctl

namespace rotary::ctl {
namespace {

void print_modes(const boost::json::value& v) {
  std::vector<std::vector<std::string>> rows{
      {"DIR", "MODE", "ALPHA", "BETA", "RATE", "V_M_S", "RPM", "RADIUS_M", "S/TURN", "M/TURN", "CL", "CD"}};
  for (const auto& m : v.at("modes").as_array()) {
    rows.push_back({std::string(m.at("direction").as_string()), m.at("stable").as_bool() ? "stable" : "unstable",
                    num(m.at("alpha_deg"), 3), num(m.at("beta_deg"), 3), num(m.at("omega_b_2v"), 3),
                    num(m.at("velocity_m_s"), 3), num(m.at("rate_rpm"), 3), num(m.at("radius_m"), 2),
                    num(m.at("turn_period_s"), 3), num(m.at("height_loss_per_turn_m"), 3), num(m.at("CL"), 3),
                    num(m.at("CD"), 3)});
  }
  if (rows.size() == 1) {
    std::cout << "no steady spin predicted (" << num(v.at("points_used")) << " points)\n";
    return;
  }
  print_table(rows);
  std::cout << "(" << num(v.at("points_used")) << " points";
  if (const auto* at = v.as_object().if_contains("computed_at"))
    std::cout << ", computed " << std::string(at->as_string());
  std::cout << ")\n";
}

}  // namespace

int predictions_cmd(const GlobalOptions& options, Args& a) {
  Session s(options, "engineer");
  const auto dataset = a.take_flag("--dataset");
  if (!dataset) throw CliError(exit_usage, "predictions --dataset ID [--mass-case ID | --inline MASS_CASE.json]");
  const auto mass_case = a.take_flag("--mass-case");
  const auto inline_file = a.take_flag("--inline");
  a.finish();
  const auto v = inline_file ? s.call("POST", "/api/v1/datasets/" + *dataset + "/predict", read_file(*inline_file),
                                      "application/json")
                             : s.call("GET", "/api/v1/datasets/" + *dataset + "/prediction" +
                                                 (mass_case ? "?mass_case=" + *mass_case : std::string()));
  if (s.options().json) return print_json(v), 0;
  print_modes(v);
  return 0;
}

}  // namespace rotary::ctl

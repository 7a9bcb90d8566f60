// rotaryctl simulate / simulations: queue a 6-DOF simulation, wait for it, show its
// spin metrics, export its history, evaluate a test card against it.
#include <algorithm>
#include <boost/json.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "tools/rotaryctl/cli.hpp"

namespace json = boost::json;

namespace rotary::ctl {

// "3,4,7" → [3, 4, 7].
json::array id_list(const std::string& spec, const std::string& flag) {
  json::array ids;
  std::size_t start = 0;
  for (;;) {
    const auto comma = spec.find(',', start);
    const std::string item = spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::size_t used = 0;
    long long id = 0;
    try {
      id = std::stoll(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || id < 1) {
      throw CliError(exit_usage, flag + ": '" + item + "' is not an id (give ID,ID,...)");
    }
    ids.push_back(id);
    if (comma == std::string::npos) return ids;
    start = comma + 1;
  }
}

std::optional<json::object> aero_from_flags(Args& a, const std::string& command) {
  const auto datasets = a.take_flag("--aero-datasets");
  const auto configuration = a.take_flag("--aero-configuration");
  const auto oscillation = a.take_flag("--oscillation-tables");
  if (datasets && configuration) {
    throw CliError(exit_usage, command + ": --aero-datasets or --aero-configuration, not both");
  }
  if (!datasets && !configuration) {
    if (oscillation) {
      throw CliError(exit_usage, command + ": --oscillation-tables go with --aero-datasets or --aero-configuration");
    }
    return std::nullopt;
  }
  json::object aero{{"model", "datasets"}};
  if (datasets) aero["dataset_ids"] = id_list(*datasets, "--aero-datasets");
  if (configuration) aero["configuration_id"] = std::stoll(*configuration);
  if (oscillation) aero["oscillation_table_ids"] = id_list(*oscillation, "--oscillation-tables");
  return aero;
}

namespace {

std::string opt(const json::value& v, int precision = 4) { return v.is_null() ? "-" : num(v, precision); }

// "t:de:da:dr,t:de:da:dr,…" → control knots.
json::array control_knots(const std::string& spec) {
  json::array knots;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const auto comma = spec.find(',', start);
    const std::string knot = spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double t = 0, de = 0, da = 0, dr = 0;
    char tail = 0;
    if (std::sscanf(knot.c_str(), "%lf:%lf:%lf:%lf%c", &t, &de, &da, &dr, &tail) != 4) {
      throw CliError(exit_usage, "--controls: '" + knot + "' is not t:de:da:dr (seconds, degrees)");
    }
    knots.push_back({{"t_s", t}, {"de_deg", de}, {"da_deg", da}, {"dr_deg", dr}});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return knots;
}

json::object request_from_flags(Args& a) {
  json::object body;
  const auto aircraft = a.take_flag("--aircraft");
  if (!aircraft) throw CliError(exit_usage, "simulate needs --aircraft ID (or --file REQUEST.json)");
  body["aircraft_id"] = std::stoll(*aircraft);
  const auto mode = a.take_flag("--mode");
  const auto trim = a.take_flag("--trim");
  const auto altitude = a.take_flag("--altitude");
  if (mode.has_value() == trim.has_value()) {
    throw CliError(exit_usage, "simulate: start --mode DATASET (on its predicted stable spin) or --trim V_M_S");
  }
  json::object initial;
  if (mode) {
    initial = {{"kind", "mode"}, {"dataset_id", std::stoll(*mode)}};
    if (auto d = a.take_flag("--direction")) initial["direction"] = *d;
  } else {
    initial = {{"kind", "trim"}, {"velocity_m_s", std::stod(*trim)}};
  }
  if (altitude) initial["altitude_m"] = std::stod(*altitude);
  body["initial"] = std::move(initial);
  if (auto v = a.take_flag("--mass-case")) body["mass_case_id"] = std::stoll(*v);
  if (auto v = a.take_flag("--controls")) body["controls"] = control_knots(*v);
  if (auto v = a.take_flag("--recovery-at")) body["recovery_at_s"] = std::stod(*v);
  if (auto v = a.take_flag("--duration")) body["duration_s"] = std::stod(*v);
  if (auto v = a.take_flag("--stepper")) body["stepper"] = *v;
  if (auto v = a.take_flag("--outside-data")) body["outside_data"] = *v;
  if (auto v = a.take_flag("--ground")) body["ground_altitude_m"] = std::stod(*v);
  if (auto aero = aero_from_flags(a, "simulate")) body["aero"] = std::move(*aero);
  return body;
}

// "stopped: ground at 41.2 s; outside the data 13.1 s from 10.7 s: static alpha_deg
// [-5, 85] to 175 for 12.9 s, …" — or that it stayed inside.
std::string envelope_line(const json::value& m) {
  const auto* e = m.as_object().if_contains("envelope");
  if (e == nullptr || !e->is_object()) return "  (no envelope recorded)";
  std::string line = "  stopped: " + (m.at("stopped").is_string() ? std::string(m.at("stopped").as_string()) : "-");
  if (const auto& so = m.at("stopped_outside"); so.is_object()) {
    line += " (" + std::string(so.at("table").as_string()) + " " + std::string(so.at("variable").as_string()) + " " +
            opt(so.at("value"), 4) + ")";
  }
  if (e->at("first_exit_s").is_null()) return line + "; inside the aerodynamic data throughout";
  line += "; outside the data " + num(e->at("outside_s"), 3) + " s from " + num(e->at("first_exit_s"), 3) + " s:";
  // Table by table, in the order they were first left: "static: alpha_deg [-5, 85]
  // to 175 for 12.9 s, beta_deg …; rotary: …".
  std::vector<std::pair<std::string, std::string>> tables;
  for (const auto& x : e->at("excursions").as_array()) {
    const std::string table(x.at("table").as_string());
    const auto& range = x.at("range").as_array();
    const std::string what = std::string(x.at("variable").as_string()) + " [" + num(range[0], 4) + ", " +
                             num(range[1], 4) + "] to " + opt(x.at("worst"), 4) + " for " + num(x.at("outside_s"), 3) +
                             " s";
    auto it = std::find_if(tables.begin(), tables.end(), [&](const auto& t) { return t.first == table; });
    if (it == tables.end()) {
      tables.emplace_back(table, what);
    } else {
      it->second += ", " + what;
    }
  }
  for (std::size_t i = 0; i < tables.size(); ++i) {
    line += std::string(i == 0 ? " " : "; ") + tables[i].first + ": " + tables[i].second;
  }
  return line;
}

void print_metrics(const json::value& sim) {
  const auto& m = sim.at("metrics");
  std::cout << "simulation " << num(sim.at("id")) << ": " << std::string(sim.at("state").as_string());
  if (m.is_null()) {
    std::cout << (sim.at("error").is_null() ? "" : ": " + std::string(sim.at("error").as_string())) << "\n";
    return;
  }
  std::cout << ", spin " << std::string(m.at("kind").as_string()) << "\n";
  std::vector<std::vector<std::string>> rows{{"  PHASE", "FROM_S", "TO_S", "TURNS", "S/TURN", "M/TURN", "ALPHA_DEG",
                                              "THETA_DEG", "PHI_AMPL", "V_M_S", "OUT_S"}};
  for (const auto& p : m.at("phases").as_array()) {
    const auto range = [&](const char* k) {
      const auto& o = p.at(k);
      return num(o.at("mean"), 3) + " [" + num(o.at("min"), 3) + ", " + num(o.at("max"), 3) + "]";
    };
    rows.push_back({"  " + std::string(p.at("name").as_string()), num(p.at("start_s"), 3), num(p.at("end_s"), 3),
                    num(p.at("turns"), 3), opt(p.at("seconds_per_turn"), 3), opt(p.at("height_loss_per_turn_m"), 3),
                    range("alpha_deg"), range("theta_deg"), num(p.at("phi_deg").at("amplitude"), 3),
                    range("velocity_m_s"),
                    p.as_object().contains("outside_s")
                        ? num(p.at("outside_s"), 3) + (p.at("beyond_data").as_bool() ? " beyond" : "")
                        : "-"});
  }
  print_table(rows);
  std::cout << envelope_line(m) << "\n";
  if (!m.at("turns_to_recover").is_null()) {
    std::cout << "  recovered at " << num(m.at("recovered_at_s"), 3) << " s: " << num(m.at("turns_to_recover"), 3)
              << " turns, " << num(m.at("height_to_recover_m"), 3) << " m, " << num(m.at("seconds_to_recover"), 3)
              << " s after the recovery input\n";
  }
}

json::value wait_for(Session& s, const std::string& id) {
  for (;;) {
    auto v = s.call("GET", "/api/v1/simulations/" + id);
    const auto state = v.at("state").as_string();
    if (state == "completed" || state == "failed" || state == "cancelled") return v;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void print_card(const json::value& r) {
  std::cout << "card " << std::string(r.at("name").as_string()) << ": " << num(r.at("checks_passed")) << " passed, "
            << num(r.at("checks_failed")) << " failed\n";
  std::vector<std::vector<std::string>> rows{{"  ITEM", "PHASE", "QUANTITY", "EXPECTED", "MEASURED", "RESULT"}};
  for (const auto& it : r.at("items").as_array()) {
    for (const auto& c : it.at("checks").as_array()) {
      std::string expected = c.as_object().contains("equals") ? std::string(c.at("equals").as_string())
                                                              : "[" + opt(c.at("min")) + ", " + opt(c.at("max")) + "]";
      const auto& m = c.at("measured");
      rows.push_back({"  " + std::string(it.at("id").as_string()), std::string(it.at("phase").as_string()),
                      std::string(c.at("quantity").as_string()), expected,
                      m.is_string() ? std::string(m.as_string()) : opt(m),
                      c.at("passed").as_bool() ? "pass" : "FAIL: " + std::string(c.at("why").as_string())});
    }
  }
  print_table(rows);
}

}  // namespace

int simulate_cmd(const GlobalOptions& options, Args& a) {
  Session s(options, "engineer");
  const auto file = a.take_flag("--file");
  const bool wait = a.take_switch("--wait");
  const std::string body = file ? read_file(*file) : json::serialize(request_from_flags(a));
  a.finish();
  const auto v = s.call("POST", "/api/v1/simulations", body, "application/json");
  const std::string id = num(v.at("id"));
  if (!wait) {
    if (s.options().json) return print_json(v), 0;
    std::cout << "simulation " << id << " queued\n";
    return 0;
  }
  const auto done = wait_for(s, id);
  if (s.options().json) {
    print_json(done);
  } else {
    print_metrics(done);
  }
  return done.at("state") == "completed" ? 0 : exit_api;
}

int oscillation_cmd(const GlobalOptions& options, Args& a, const std::string& sub) {
  Session s(options, "engineer");
  if (sub == "import") {
    const auto aircraft = a.take_flag("--aircraft");
    const auto name = a.take_flag("--name");
    const std::string file = a.take_positional("forced-oscillation table CSV");
    a.finish();
    if (!aircraft) throw CliError(exit_usage, "oscillation import needs --aircraft ID");
    const std::string target =
        "/api/v1/aircraft/" + *aircraft + "/oscillation-tables" + (name ? "?name=" + url_encode(*name) : std::string());
    const auto v = s.call("POST", target, read_file(file), "text/csv");
    if (s.options().json) return print_json(v), 0;
    std::cout << "oscillation table " << num(v.at("id")) << " (" << std::string(v.at("name").as_string()) << ", "
              << std::string(v.at("rate").as_string()) << ", " << num(v.at("alpha_count")) << " α × "
              << num(v.at("rate_count")) << " rates) imported from " << file << "\n";
    return 0;
  }
  if (sub == "list") {
    const auto aircraft = a.take_flag("--aircraft");
    a.finish();
    if (!aircraft) throw CliError(exit_usage, "oscillation list needs --aircraft ID");
    const auto v = s.call("GET", "/api/v1/aircraft/" + *aircraft + "/oscillation-tables");
    if (s.options().json) return print_json(v), 0;
    std::vector<std::vector<std::string>> rows{{"ID", "NAME", "RATE", "OUTPUTS", "ALPHAS", "RATES", "CREATED"}};
    for (const auto& t : v.at("oscillation_tables").as_array()) {
      std::string outputs;
      for (const auto& o : t.at("outputs").as_array())
        outputs += (outputs.empty() ? "" : ",") + std::string(o.as_string());
      rows.push_back({num(t.at("id")), std::string(t.at("name").as_string()), std::string(t.at("rate").as_string()),
                      outputs, num(t.at("alpha_count")), num(t.at("rate_count")),
                      std::string(t.at("created_at").as_string())});
    }
    print_table(rows);
    return 0;
  }
  throw CliError(exit_usage, "oscillation import --aircraft ID [--name N] FILE.csv | list --aircraft ID");
}

int simulations_cmd(const GlobalOptions& options, Args& a, const std::string& sub) {
  Session s(options, "engineer");
  if (sub == "list") {
    a.finish();
    const auto v = s.call("GET", "/api/v1/simulations");
    if (s.options().json) return print_json(v), 0;
    std::vector<std::vector<std::string>> rows{{"ID", "AIRCRAFT", "STATE", "SPIN", "ROWS", "CREATED"}};
    for (const auto& x : v.at("simulations").as_array()) {
      const auto& m = x.at("metrics");
      rows.push_back({num(x.at("id")), num(x.at("aircraft_id")), std::string(x.at("state").as_string()),
                      m.is_null() ? "-" : std::string(m.at("kind").as_string()), num(x.at("rows")),
                      std::string(x.at("created_at").as_string())});
    }
    print_table(rows);
    return 0;
  }
  const std::string id = a.take_positional("simulation id");
  if (sub == "show") {
    a.finish();
    const auto v = s.call("GET", "/api/v1/simulations/" + id);
    if (s.options().json) return print_json(v), 0;
    print_metrics(v);
    return 0;
  }
  if (sub == "history") {
    const std::string format = a.take_flag("--format").value_or("csv");
    const auto out = a.take_flag("-o");
    a.finish();
    const auto r = s.raw("GET", "/api/v1/simulations/" + id + "/history?format=" + url_encode(format));
    if (r.status != 200) throw api_error(r);
    if (out) {
      write_file(*out, r.body);
      std::cerr << "wrote " << r.body.size() << " bytes to " << *out << "\n";
    } else {
      std::cout << r.body;
    }
    return 0;
  }
  if (sub == "cancel") {
    a.finish();
    const auto v = s.call("POST", "/api/v1/simulations/" + id + "/cancel");
    if (s.options().json) return print_json(v), 0;
    std::cout << "simulation " << id << ": " << std::string(v.at("state").as_string()) << ", " << num(v.at("rows"))
              << " rows kept\n";
    return 0;
  }
  if (sub == "card") {
    const std::string card = a.take_positional("test card JSON file");
    a.finish();
    const auto v = s.call("POST", "/api/v1/simulations/" + id + "/card", read_file(card), "application/json");
    if (s.options().json) return print_json(v), 0;
    print_card(v);
    return v.at("passed").as_bool() ? 0 : exit_api;
  }
  throw CliError(
      exit_usage,
      "simulations list | show ID | cancel ID | history ID [--format csv|json] [-o FILE] | card ID CARD.json");
}

}  // namespace rotary::ctl

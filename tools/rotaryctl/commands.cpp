// rotaryctl commands of the foundation: health, aircraft, imports, datasets,
// exports, mass cases and tokens.
#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "tools/rotaryctl/cli.hpp"

namespace rotary::ctl {
namespace {

namespace json = boost::json;

std::string str(const json::value& v) {
  if (v.is_string()) return std::string(v.get_string());
  return num(v);
}

std::string controls_text(const json::value& c) {
  const auto& o = c.as_object();
  return "de " + num(o.at("de_deg")) + " da " + num(o.at("da_deg")) + " dr " + num(o.at("dr_deg"));
}

int health(Session& s, Args& a) {
  a.finish();
  const auto v = s.call("GET", "/api/v1/health");
  if (s.options().json) {
    print_json(v);
  } else {
    std::cout << s.options().url << ": " << str(v.at("status")) << ", rotaryd " << str(v.at("version")) << ", schema "
              << num(v.at("schema_version")) << "\n";
  }
  return 0;
}

int aircraft_list(Session& s, Args& a) {
  a.finish();
  const auto v = s.call("GET", "/api/v1/aircraft");
  if (s.options().json) return print_json(v), 0;
  std::vector<std::vector<std::string>> rows{{"ID", "NAME", "SPAN_M", "AREA_M2", "CHORD_M"}};
  for (const auto& ac : v.at("aircraft").as_array()) {
    const auto& ref = ac.at("reference");
    rows.push_back(
        {num(ac.at("id")), str(ac.at("name")), num(ref.at("span_m")), num(ref.at("area_m2")), num(ref.at("chord_m"))});
  }
  print_table(rows);
  return 0;
}

int aircraft_show(Session& s, Args& a) {
  const std::string id = a.take_positional("aircraft id");
  a.finish();
  const auto v = s.call("GET", "/api/v1/aircraft/" + id);
  if (s.options().json) return print_json(v), 0;
  std::cout << "aircraft " << num(v.at("id")) << ": " << str(v.at("name")) << "\n";
  std::cout << "mass cases:\n";
  std::vector<std::vector<std::string>> rows{{"  ID", "NAME", "MASS_KG", "IXX", "IYY", "IZZ", "CG", "ALT_M"}};
  for (const auto& m : v.at("mass_cases").as_array()) {
    rows.push_back({"  " + num(m.at("id")), str(m.at("name")), num(m.at("mass_kg")), num(m.at("ixx_kg_m2")),
                    num(m.at("iyy_kg_m2")), num(m.at("izz_kg_m2")), num(m.at("cg_x_frac_chord")),
                    num(m.at("altitude_m"))});
  }
  print_table(rows);
  std::cout << "configurations:\n";
  for (const auto& c : v.at("configurations").as_array()) {
    std::cout << "  " << num(c.at("id")) << "  " << str(c.at("name")) << "\n";
  }
  return 0;
}

std::string import_table(Session& s, const std::string& aircraft_id, const std::string& file,
                         const std::optional<std::string>& config) {
  std::string target = "/api/v1/aircraft/" + aircraft_id +
                       "/import?label=" + url_encode(std::filesystem::path(file).filename().string());
  if (config) target += "&config=" + url_encode(*config);
  const auto v = s.call("POST", target, read_file(file), "text/csv");
  if (s.options().json) {
    print_json(v);
  } else {
    for (const auto& d : v.at("datasets").as_array()) {
      std::cout << file << ": dataset " << num(d.at("id")) << " (" << controls_text(d.at("controls")) << "), "
                << num(d.at("points")) << " points\n";
    }
  }
  return std::string();
}

int import_cmd(Session& s, Args& a) {
  const auto aircraft = a.take_flag("--aircraft");
  if (!aircraft) throw CliError(exit_usage, "import needs --aircraft ID");
  const auto config = a.take_flag("--config");
  const auto files = a.take_rest();
  a.finish();
  if (files.empty()) throw CliError(exit_usage, "import needs at least one CSV file");
  for (const auto& f : files) import_table(s, *aircraft, f, config);
  return 0;
}

// Creates the aircraft of a JSON file (or finds it by name) and imports the tables
// not yet imported for it (matched by file name), so running it twice is harmless.
int load_cmd(Session& s, Args& a) {
  const auto config = a.take_flag("--config");
  const std::string aircraft_file = a.take_positional("aircraft JSON file");
  const auto tables = a.take_rest();
  a.finish();
  const std::string body = read_file(aircraft_file);
  boost::system::error_code ec;
  const auto spec = json::parse(body, ec);
  if (ec || !spec.is_object() || !spec.as_object().contains("name")) {
    throw CliError(exit_usage, aircraft_file + " is not an aircraft JSON file");
  }
  std::string id;
  const auto existing = s.call("GET", "/api/v1/aircraft");
  for (const auto& ac : existing.at("aircraft").as_array()) {
    if (ac.at("name") == spec.at("name")) id = num(ac.at("id"));
  }
  if (id.empty()) {
    id = num(s.call("POST", "/api/v1/aircraft", body, "application/json").at("id"));
    std::cout << "aircraft " << id << " created: " << str(spec.at("name")) << "\n";
  } else {
    std::cout << "aircraft " << id << " exists: " << str(spec.at("name")) << "\n";
  }
  const auto aircraft = s.call("GET", "/api/v1/aircraft/" + id);
  const auto& imports = aircraft.at("imports").as_array();
  for (const auto& t : tables) {
    const std::string label = std::filesystem::path(t).filename().string();
    const bool done = std::any_of(imports.begin(), imports.end(), [&](const json::value& i) {
      return i.at("label").is_string() && i.at("label").get_string() == label;
    });
    if (done) {
      std::cout << t << ": already imported\n";
      continue;
    }
    import_table(s, id, t, config);
  }
  return 0;
}

int datasets_cmd(Session& s, Args& a) {
  const auto aircraft = a.take_flag("--aircraft");
  a.finish();
  const auto v = s.call("GET", "/api/v1/datasets" + (aircraft ? "?aircraft=" + *aircraft : std::string()));
  if (s.options().json) return print_json(v), 0;
  std::vector<std::vector<std::string>> rows{{"ID", "AIRCRAFT", "CONFIG", "DE", "DA", "DR", "POINTS", "CREATED BY"}};
  for (const auto& d : v.at("datasets").as_array()) {
    const auto& c = d.at("controls");
    rows.push_back({num(d.at("id")), num(d.at("aircraft_id")), str(d.at("configuration")), num(c.at("de_deg")),
                    num(c.at("da_deg")), num(c.at("dr_deg")), num(d.at("points")), str(d.at("source"))});
  }
  print_table(rows);
  return 0;
}

int mass_case_cmd(Session& s, Args& a, const std::string& sub) {
  if (sub == "add") {
    const auto aircraft = a.take_flag("--aircraft");
    if (!aircraft) throw CliError(exit_usage, "mass-case add needs --aircraft ID");
    const std::string file = a.take_positional("mass case JSON file");
    a.finish();
    const auto v = s.call("POST", "/api/v1/aircraft/" + *aircraft + "/mass-cases", read_file(file), "application/json");
    std::cout << "mass case " << num(v.at("id")) << " created\n";
    return 0;
  }
  const std::string id = a.take_positional("mass case id");
  a.finish();
  if (sub == "show") {
    print_json(s.call("GET", "/api/v1/mass-cases/" + id));
  } else if (sub == "delete") {
    s.call("DELETE", "/api/v1/mass-cases/" + id);
    std::cout << "mass case " << id << " deleted\n";
  } else {
    throw CliError(exit_usage, "mass-case add|show|delete");
  }
  return 0;
}

int tokens_cmd(Session& s, Args& a, const std::string& sub) {
  if (sub == "list") {
    a.finish();
    const auto v = s.call("GET", "/api/v1/tokens");
    if (s.options().json) return print_json(v), 0;
    std::vector<std::vector<std::string>> rows{{"ID", "ROLE", "NAME", "CREATED", "REVOKED"}};
    for (const auto& t : v.at("tokens").as_array()) {
      rows.push_back({num(t.at("id")), str(t.at("role")), str(t.at("name")), str(t.at("created_at")),
                      t.at("revoked_at").is_null() ? "-" : str(t.at("revoked_at"))});
    }
    print_table(rows);
    return 0;
  }
  if (sub == "create") {
    const std::string role = a.take_positional("role (admin, operator or engineer)");
    const auto name = a.take_flag("--name");
    a.finish();
    json::object body{{"role", role}};
    if (name) body["name"] = *name;
    const auto v = s.call("POST", "/api/v1/tokens", json::serialize(body), "application/json");
    if (s.options().json) return print_json(v), 0;
    std::cout << str(v.at("token")) << "\n";
    std::cerr << "token " << num(v.at("id")) << " (" << role << "): shown once, keep it safe\n";
    return 0;
  }
  if (sub == "revoke") {
    const std::string id = a.take_positional("token id");
    a.finish();
    s.call("DELETE", "/api/v1/tokens/" + id);
    std::cout << "token " << id << " revoked\n";
    return 0;
  }
  throw CliError(exit_usage, "tokens list|create ROLE|revoke ID");
}

// The database's copy from POST /api/v1/admin/backup, streamed to a file beside
// FILE and renamed once whole (the size the server declared, to the byte).
int backup(Session& s, Args& a) {
  const std::string file = a.take_positional("backup file");
  a.finish();
  if (std::filesystem::exists(file)) throw CliError(exit_usage, file + " exists already");
  const std::string part = file + ".part";
  std::ofstream out(part, std::ios::binary | std::ios::trunc);
  if (!out) throw CliError(exit_usage, "cannot write " + part);
  client::HttpResponse head;
  std::uintmax_t bytes = 0;
  s.http().stream(
      "POST", "/api/v1/admin/backup",
      [&](std::string_view piece) {
        if (head.status != 200) {
          head.body.append(piece);
          return head.body.size() < 64 * 1024;
        }
        out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
        bytes += piece.size();
        return static_cast<bool>(out);
      },
      [&](const client::HttpResponse& h) { head = h; });
  out.close();
  const auto declared = head.header("x-backup-bytes");
  if (head.status != 200 || !out || !declared || std::to_string(bytes) != *declared) {
    std::filesystem::remove(part);
    if (head.status != 200) throw api_error(head);
    throw CliError(exit_connection, "the backup arrived incomplete (" + std::to_string(bytes) + " of " +
                                        declared.value_or("?") + " bytes)");
  }
  std::filesystem::rename(part, file);
  std::cerr << "wrote a backup of " << bytes << " bytes to " << file
            << " (restore: rotaryd --data-dir EMPTY_DIR --restore " << file << ")\n";
  return 0;
}

int check(Session& s, Args& a) {
  const bool quick = a.take_switch("--quick");
  a.finish();
  const auto v = s.call("POST", std::string("/api/v1/admin/check?kind=") + (quick ? "quick" : "full"));
  if (s.options().json) return print_json(v), 0;
  std::cout << (v.at("ok").as_bool() ? "database ok" : "database DAMAGED") << " (" << str(v.at("kind")) << ", "
            << num(v.at("seconds")) << " s)\n";
  for (const auto& p : v.at("problems").as_array()) std::cout << "  " << str(p) << "\n";
  return v.at("ok").as_bool() ? 0 : exit_api;
}

}  // namespace

int run_command(GlobalOptions options, Args args, const std::string& command) {
  // Each command asks tokens.json for the least role that may run it.
  if (command == "health") {
    Session s(options, "engineer");
    return health(s, args);
  }
  if (command == "backup" || command == "check") {
    Session s(options, "admin");
    return command == "backup" ? backup(s, args) : check(s, args);
  }
  if (command == "aircraft") {
    const std::string sub = args.take_optional_positional().value_or("list");
    if (sub == "create") {
      Session s(options, "operator");
      const std::string file = args.take_positional("aircraft JSON file");
      args.finish();
      const auto v = s.call("POST", "/api/v1/aircraft", read_file(file), "application/json");
      std::cout << "aircraft " << num(v.at("id")) << " created\n";
      return 0;
    }
    Session s(options, "engineer");
    if (sub == "list") return aircraft_list(s, args);
    if (sub == "show") return aircraft_show(s, args);
    throw CliError(exit_usage, "aircraft list|show ID|create FILE");
  }
  if (command == "load") {
    Session s(options, "operator");
    return load_cmd(s, args);
  }
  if (command == "import") {
    Session s(options, "operator");
    return import_cmd(s, args);
  }
  if (command == "datasets") {
    Session s(options, "engineer");
    return datasets_cmd(s, args);
  }
  if (command == "export") {
    Session s(options, "engineer");
    return export_cmd(s, args);
  }
  if (command == "mass-case") {
    Session s(options, "engineer");
    return mass_case_cmd(s, args, args.take_positional("mass-case subcommand"));
  }
  if (command == "tokens") {
    Session s(options, "admin");
    return tokens_cmd(s, args, args.take_optional_positional().value_or("list"));
  }
  if (command == "runs") return runs_cmd(options, args, args.take_optional_positional().value_or("list"));
  if (command == "configuration") {
    return configuration_cmd(options, args, args.take_optional_positional().value_or("show"));
  }
  if (command == "predictions") return predictions_cmd(options, args);
  if (command == "simulate") return simulate_cmd(options, args);
  if (command == "simulations") {
    return simulations_cmd(options, args, args.take_optional_positional().value_or("list"));
  }
  if (command == "oscillation") return oscillation_cmd(options, args, args.take_optional_positional().value_or("list"));
  if (command == "rigs") return rigs_cmd(options, args, args.take_optional_positional().value_or("list"));
  if (command == "trainer") return trainer_cmd(options, args, args.take_optional_positional().value_or("list"));
  if (command == "get") {
    // Any GET, body to stdout: for scripts and for looking at what the API says.
    Session s(options, "engineer");
    const std::string path = args.take_positional("path (e.g. /api/v1/datasets/1)");
    args.finish();
    const auto r = s.raw("GET", path);
    if (r.status < 200 || r.status >= 300) throw api_error(r);
    std::cout << r.body;
    if (!r.body.empty() && r.body.back() != '\n') std::cout << "\n";
    return 0;
  }
  throw CliError(exit_usage, "unknown command '" + command + "' (see rotaryctl --help)");
}

}  // namespace rotary::ctl

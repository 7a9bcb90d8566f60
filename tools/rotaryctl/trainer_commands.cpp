// rotaryctl trainer: spin-trainer parameter sets (load, list, show), their acceptance
// cards flown for a number of seeds, and trainers generated from an aircraft's 6-DOF
// flights on its data (a job: its simulations, the fit, the residuals); cards kept
// with a trainer for its sessions, and the real-time sessions flown.
#include <boost/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <thread>

#include "tools/rotaryctl/cli.hpp"

namespace json = boost::json;

// Its own namespace: rotaryctl builds as one unity file, beside other files' text() and id_list().
namespace rotary::ctl::trainer {
namespace {

constexpr const char* trainer_usage =
    "trainer [list] | load FILE.json | show ID [--parameters-out FILE] [--card-out FILE] | job ID\n"
    "  | card --trainer ID FILE.json | cards --trainer ID | sessions [--ended]\n"
    "  | acceptance --trainer ID --card FILE|generated [--seeds N]\n"
    "  | generate --aircraft ID [--mass-case ID] [--direction right|left] [--altitude M] [--velocity M_S]\n"
    "             [--name NAME] [--aero-datasets ID,ID | --aero-configuration ID [--oscillation-tables ID,ID]]\n"
    "             [--no-wait]";

// A string as it is, anything else as a number (null: "-").
std::string text(const json::value& v) {
  if (v.is_string()) return std::string(v.get_string());
  if (v.is_bool()) return v.get_bool() ? "yes" : "no";
  return num(v);
}

// A member of an object, or null when it is missing.
const json::value& member(const json::value& o, const char* key) {
  static const json::value null_value;
  const auto* obj = o.if_object();
  const auto* v = obj != nullptr ? obj->if_contains(key) : nullptr;
  return v != nullptr ? *v : null_value;
}

// A whole id for a path or a body ("--trainer: 'x' is not an id").
long long integer(const std::string& what, const std::string& value, const char* noun = "an id") {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || v < 1) {
    throw CliError(exit_usage, what + ": '" + value + "' is not " + noun);
  }
  return v;
}

double number(const std::string& flag, const std::string& value) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v)) {
    throw CliError(exit_usage, flag + ": '" + value + "' is not a number");
  }
  return v;
}

json::value parse_file(const std::string& path, const char* what) {
  boost::system::error_code ec;
  auto v = json::parse(read_file(path), ec);
  if (ec) throw CliError(exit_usage, path + " is not " + what + " (" + ec.message() + ")");
  return v;
}

// "spin 12, recovery controls 13, …" in the job's order.
std::string simulations_text(const json::value& sims) {
  if (!sims.is_object() || sims.as_object().empty()) return "-";
  std::string out;
  for (const auto& kv : sims.as_object()) {
    out += (out.empty() ? "" : ", ") + std::string(kv.key()) + " " + text(kv.value());
  }
  return out;
}

// ---- acceptance -----------------------------------------------------------------

std::string expected_text(const json::value& c) {
  if (const auto& eq = member(c, "equals"); !eq.is_null()) return text(eq);
  const auto& lo = member(c, "min");
  const auto& hi = member(c, "max");
  if (lo.is_null() && hi.is_null()) return "-";
  return "[" + num(lo) + ", " + num(hi) + "]";
}

// Over the seeds: "4.12" when they agree, else "3.9..4.3"; "-" for a check without numbers.
std::string measured_text(const json::value& c) {
  const auto& lo = member(c, "measured_min");
  const auto& hi = member(c, "measured_max");
  if (lo.is_null() && hi.is_null()) return "-";
  const std::string a = num(lo), b = num(hi);
  return a == b ? a : a + ".." + b;
}

std::size_t items_passed(const json::value& r) {
  std::size_t n = 0;
  for (const auto& it : r.at("items").as_array())
    if (member(it, "passed") == true) ++n;
  return n;
}

// "card NAME: PASSED (5/5 items, 20 seeds)".
std::string verdict_line(const json::value& r) {
  return "card " + text(r.at("card")) + ": " + (r.at("passed").as_bool() ? "PASSED" : "FAILED") + " (" +
         std::to_string(items_passed(r)) + "/" + std::to_string(r.at("items").as_array().size()) + " items, " +
         std::to_string(r.at("seeds").as_array().size()) + " seeds)";
}

void print_acceptance(const json::value& r, const std::string& indent = "") {
  const std::size_t seeds = r.at("seeds").as_array().size();
  const std::string of_seeds = "/" + std::to_string(seeds);
  std::vector<std::vector<std::string>> rows{
      {indent + "ITEM", "PHASE", "QUANTITY", "EXPECTED", "MEASURED", "SEEDS_PASSED", "RESULT"}};
  for (const auto& it : r.at("items").as_array()) {
    for (const auto& c : it.at("checks").as_array()) {
      const auto passed = c.at("seeds_passed").to_number<std::int64_t>();
      const bool ok = passed == static_cast<std::int64_t>(seeds);
      const auto& why = member(c, "first_failure");
      rows.push_back({indent + text(it.at("item")), text(it.at("phase")), text(c.at("quantity")), expected_text(c),
                      measured_text(c), std::to_string(passed) + of_seeds,
                      ok ? "pass" : "FAIL" + (why.is_null() ? std::string() : ": " + text(why))});
    }
  }
  print_table(rows);
  for (const auto& it : r.at("items").as_array()) {
    std::cout << indent << "item " << text(it.at("item")) << " (" << text(it.at("test_item")) << "; flight "
              << text(it.at("flight")) << "): " << (it.at("passed").as_bool() ? "passed" : "FAILED") << ", "
              << num(it.at("seeds_passed")) << of_seeds << " seeds\n";
  }
  const auto& nc = member(r, "not_checkable");
  if (nc.is_array() && !nc.as_array().empty()) {
    std::cout << indent << "not checkable:\n";
    for (const auto& n : nc.as_array()) {
      std::cout << indent << "  item " << text(n.at("item")) << ": \"" << text(n.at("phrase"))
                << "\": " << text(n.at("why")) << "\n";
    }
  }
  std::cout << indent << verdict_line(r) << "\n";
}

int acceptance(Session& s, Args& a) {
  const auto trainer = a.take_flag("--trainer");
  const auto card = a.take_flag("--card");
  const auto seeds = a.take_flag("--seeds");
  a.finish();
  if (!trainer || !card)
    throw CliError(exit_usage, "trainer acceptance --trainer ID --card FILE|generated [--seeds N]");
  const std::string id = std::to_string(integer("--trainer", *trainer));
  json::object body;
  body["card"] = *card == "generated" ? json::value("generated") : parse_file(*card, "a trainer card JSON file");
  body["seeds"] = seeds ? integer("--seeds", *seeds, "a number of seeds (1 or more)") : 20;
  const auto v = s.call("POST", "/api/v1/trainers/" + id + "/acceptance", json::serialize(body), "application/json");
  if (s.options().json) {
    print_json(v);
  } else {
    print_acceptance(v);
  }
  return v.at("passed").as_bool() ? 0 : exit_api;
}

// ---- cards kept with a trainer, and the real-time sessions -------------------------

int add_card(Session& s, Args& a) {
  const auto trainer = a.take_flag("--trainer");
  const std::string file = a.take_positional("trainer card JSON file");
  a.finish();
  if (!trainer) throw CliError(exit_usage, "trainer card --trainer ID FILE.json");
  const std::string id = std::to_string(integer("--trainer", *trainer));
  const auto v = s.call("POST", "/api/v1/trainers/" + id + "/cards", read_file(file), "application/json");
  if (s.options().json) return print_json(v), 0;
  std::cout << "card " << num(v.at("id")) << " of trainer " << id << ": " << text(v.at("name")) << "\n";
  return 0;
}

int cards(Session& s, Args& a) {
  const auto trainer = a.take_flag("--trainer");
  a.finish();
  if (!trainer) throw CliError(exit_usage, "trainer cards --trainer ID");
  const auto v = s.call("GET", "/api/v1/trainers/" + std::to_string(integer("--trainer", *trainer)) + "/cards");
  if (s.options().json) return print_json(v), 0;
  std::vector<std::vector<std::string>> rows{{"ID", "NAME", "ITEMS"}};
  for (const auto& c : v.at("cards").as_array()) {
    std::string items;
    for (const auto& it : member(c.at("card"), "items").as_array())
      items += (items.empty() ? "" : ", ") + text(it.at("id"));
    rows.push_back({text(c.at("id")), text(c.at("name")), items});
  }
  print_table(rows);
  return 0;
}

int sessions(Session& s, Args& a) {
  const bool ended = a.take_switch("--ended");
  a.finish();
  const auto v = s.call("GET", std::string("/api/v1/trainer-sessions") + (ended ? "?ended=true" : ""));
  if (s.options().json) return print_json(v), 0;
  std::vector<std::vector<std::string>> rows{
      {"ID", "STATE", "TRAINER", "PILOT", "T_S", "PHASE", "FROZEN", "END", "SIMULATION", "VERDICT"}};
  for (const auto& x : v.at("sessions").as_array()) {
    const auto& verdict = member(x, "verdict");
    rows.push_back({num(x.at("id")), text(x.at("state")), text(x.at("trainer_name")),
                    text(member(x.at("pilot"), "name")), num(x.at("t_s"), 1), text(x.at("phase")), text(x.at("frozen")),
                    text(x.at("end_reason")), text(x.at("simulation_id")),
                    verdict.is_object() ? (verdict.at("passed").as_bool() ? "passed" : "failed") : "-"});
  }
  print_table(rows);
  return 0;
}

// ---- trainers -------------------------------------------------------------------

int list(Session& s, Args& a) {
  a.finish();
  const auto v = s.call("GET", "/api/v1/trainers");
  if (s.options().json) return print_json(v), 0;
  std::vector<std::vector<std::string>> rows{{"ID", "NAME", "AIRCRAFT", "NORMAL_FLIGHT", "GENERATED", "CREATED"}};
  for (const auto& t : v.at("trainers").as_array()) {
    rows.push_back({num(t.at("id")), text(t.at("name")), text(t.at("aircraft_id")), text(t.at("normal_flight")),
                    text(t.at("generated")), text(t.at("created_at"))});
  }
  print_table(rows);
  return 0;
}

int load(Session& s, Args& a) {
  const std::string file = a.take_positional("trainer JSON file");
  a.finish();
  const auto v = s.call("POST", "/api/v1/trainers", read_file(file), "application/json");
  if (s.options().json) return print_json(v), 0;
  std::cout << "trainer " << num(v.at("id")) << ": " << text(v.at("name")) << "\n";
  return 0;
}

// A relative residual as a percentage, an absolute one as a number.
std::string residual_text(const json::value& v, bool relative) {
  if (!v.is_number()) return text(v);
  if (!relative) return num(v, 3);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * v.to_number<double>());
  return buf;
}

// A generated trainer's provenance: how far it is from the 6-DOF flights it was fitted to.
void print_provenance(const json::value& p) {
  if (const auto& sims = member(p, "simulations"); !sims.is_null()) {
    std::cout << "fitted to simulations: " << simulations_text(sims) << "\n";
  }
  if (const auto& nc = member(p, "not_covered"); nc.is_array() && !nc.as_array().empty()) {
    std::string names;
    for (const auto& n : nc.as_array()) names += (names.empty() ? "" : ", ") + text(n);
    std::cout << "not covered by the data: " << names << "\n";
  }
  std::vector<std::vector<std::string>> rows{
      {"  FLIGHT", "QUANTITY", "SIXDOF", "TRAINER", "RESIDUAL", "TOLERANCE", "WITHIN"}};
  const auto& residuals = member(p, "residuals");
  if (residuals.is_array()) {
    for (const auto& r : residuals.as_array()) {
      const bool relative = member(r, "relative") == true;
      const auto& tol = member(r, "tolerance");
      rows.push_back(
          {"  " + text(r.at("flight")), text(r.at("quantity")), text(member(r, "sixdof")), text(member(r, "trainer")),
           residual_text(member(r, "residual"), relative),
           tol.is_null() ? "-" : (relative ? "±" + num(100.0 * tol.to_number<double>(), 3) + " %" : "±" + num(tol, 3)),
           member(r, "within") == true ? "yes" : "NO"});
    }
  }
  std::cout << "residuals (trainer against the 6-DOF)";
  if (const auto& rep = member(p, "reproduces"); rep.is_bool()) {
    std::cout << (rep.as_bool() ? ": reproduces it" : ": does NOT reproduce it");
  }
  std::cout << ":\n";
  print_table(rows);
  if (const auto& acc = member(p, "acceptance"); acc.is_object()) {
    std::cout << "acceptance at generation: " << verdict_line(acc) << "\n";
  }
}

void print_trainer(const json::value& t) {
  std::cout << "trainer " << num(t.at("id")) << ": " << text(t.at("name")) << "\n";
  std::cout << "aircraft: " << text(t.at("aircraft_id")) << ", normal flight: " << text(t.at("normal_flight"))
            << ", created " << text(t.at("created_at")) << "\n";
  const auto& p = member(t, "provenance");
  if (!t.at("generated").as_bool() || !p.is_object()) {
    std::cout << "not generated: a stored parameter set\n";
    return;
  }
  print_provenance(p);
}

void write_json_file(const std::string& path, const json::value& v, const std::string& what) {
  write_file(path, json::serialize(v) + "\n");
  std::cerr << "wrote " << what << " to " << path << "\n";
}

int show(Session& s, Args& a) {
  const auto parameters_out = a.take_flag("--parameters-out");
  const auto card_out = a.take_flag("--card-out");
  const std::string id = std::to_string(integer("trainer id", a.take_positional("trainer id")));
  a.finish();
  const auto v = s.call("GET", "/api/v1/trainers/" + id);
  if (card_out && member(v, "card").is_null()) {
    throw CliError(exit_usage, "trainer " + id + " has no card of its own (only generated trainers have one)");
  }
  if (s.options().json) {
    print_json(v);
  } else {
    print_trainer(v);
  }
  if (parameters_out) write_json_file(*parameters_out, v.at("parameters"), "the parameters");
  if (card_out) write_json_file(*card_out, v.at("card"), "the card");
  return 0;
}

// ---- generation -----------------------------------------------------------------

void print_job(const json::value& j) {
  std::cout << "trainer job " << num(j.at("id")) << ": " << text(j.at("state")) << " (aircraft "
            << text(j.at("aircraft_id")) << ", created " << text(j.at("created_at"));
  if (!member(j, "finished_at").is_null()) std::cout << ", finished " << text(j.at("finished_at"));
  std::cout << ")\n";
  std::cout << "  simulations: " << simulations_text(member(j, "simulations")) << "\n";
  if (!member(j, "trainer_id").is_null()) std::cout << "  trainer: " << num(j.at("trainer_id")) << "\n";
  if (!member(j, "error").is_null()) std::cout << "  error: " << text(j.at("error")) << "\n";
}

int job(Session& s, Args& a) {
  const std::string id = std::to_string(integer("trainer job id", a.take_positional("trainer job id")));
  a.finish();
  const auto v = s.call("GET", "/api/v1/trainer-jobs/" + id);
  if (s.options().json) return print_json(v), 0;
  print_job(v);
  return 0;
}

json::object generation_request(Args& a) {
  json::object body;
  if (auto v = a.take_flag("--mass-case")) body["mass_case_id"] = integer("--mass-case", *v);
  if (auto v = a.take_flag("--direction")) {
    if (*v != "right" && *v != "left") throw CliError(exit_usage, "--direction: right or left, not '" + *v + "'");
    body["direction"] = *v;
  }
  if (auto v = a.take_flag("--altitude")) body["altitude_m"] = number("--altitude", *v);
  if (auto v = a.take_flag("--velocity")) body["velocity_m_s"] = number("--velocity", *v);
  if (auto v = a.take_flag("--name")) body["name"] = *v;
  if (auto aero = aero_from_flags(a, "trainer generate")) body["aero"] = std::move(*aero);
  return body;
}

int generate(Session& s, Args& a) {
  const auto aircraft = a.take_flag("--aircraft");
  const bool no_wait = a.take_switch("--no-wait");
  if (!aircraft) throw CliError(exit_usage, "trainer generate needs --aircraft ID");
  const std::string aircraft_id = std::to_string(integer("--aircraft", *aircraft));
  const json::object body = generation_request(a);
  a.finish();
  const auto queued =
      s.call("POST", "/api/v1/aircraft/" + aircraft_id + "/trainer", json::serialize(body), "application/json");
  const std::string id = num(queued.at("job_id"));
  const bool as_json = s.options().json;
  if (no_wait) {
    if (as_json) return print_json(queued), 0;
    std::cout << "trainer job " << id << " queued (rotaryctl trainer job " << id << ")\n";
    return 0;
  }
  if (!as_json) std::cout << "trainer job " << id << " queued\n";
  bool shown = false;
  json::value done;
  for (;;) {
    auto v = s.call("GET", "/api/v1/trainer-jobs/" + id);
    if (!as_json && !shown && member(v, "simulations").is_object()) {
      std::cout << "trainer job " << id << ": flying simulations " << simulations_text(v.at("simulations")) << "\n"
                << std::flush;
      shown = true;
    }
    const auto state = v.at("state").as_string();
    if (state == "completed" || state == "failed") {
      done = std::move(v);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (as_json) {
    print_json(done);
    return done.at("state") == "completed" ? 0 : exit_api;
  }
  if (done.at("state") == "failed") {
    std::cout << "trainer job " << id << " failed: " << text(member(done, "error")) << "\n";
    return exit_api;
  }
  const std::string trainer = num(done.at("trainer_id"));
  std::cout << "trainer job " << id << " completed: trainer " << trainer << "\n";
  print_trainer(s.call("GET", "/api/v1/trainers/" + trainer));
  return 0;
}

}  // namespace
}  // namespace rotary::ctl::trainer

namespace rotary::ctl {

int trainer_cmd(const GlobalOptions& options, Args& a, const std::string& sub) {
  // Defining a trainer is an operator's (or admin's) part, generating one an engineer's; reading is anyone's.
  static const std::set<std::string> subs{"load", "list", "show",  "acceptance", "generate",
                                          "job",  "card", "cards", "sessions"};
  if (!subs.contains(sub)) throw CliError(exit_usage, trainer::trainer_usage);
  if (sub == "load" || sub == "card") {
    Session s(options, "operator");
    return sub == "load" ? trainer::load(s, a) : trainer::add_card(s, a);
  }
  Session s(options, "engineer");
  if (sub == "list") return trainer::list(s, a);
  if (sub == "show") return trainer::show(s, a);
  if (sub == "acceptance") return trainer::acceptance(s, a);
  if (sub == "generate") return trainer::generate(s, a);
  if (sub == "cards") return trainer::cards(s, a);
  if (sub == "sessions") return trainer::sessions(s, a);
  return trainer::job(s, a);
}

}  // namespace rotary::ctl

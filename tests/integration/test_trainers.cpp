// Spin trainers (issue 16) through the real rotaryd: the TA-4J parameter set stored
// and read back, refused field by field; Tables A2 and A3 flown for 20 seeds; a
// trainer flight as a simulation (script, or knots of pilot inputs or surfaces) with
// its metrics, history and card; a trainer generated from the GTM's 6-DOF, with its
// residuals, combinations and own card; and all of it still there after a restart.
// One daemon serves the whole suite, and the generation is made once, by the first
// test that needs it.
#include <gtest/gtest.h>

#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/daemon_process.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/client/http_client.hpp"

namespace rotary::test::trainer_api {

using namespace std::chrono_literals;

boost::json::value json_file(const std::filesystem::path& p) { return boost::json::parse(read_text(p)); }
boost::json::value ta4j_parameters() { return json_file(source_dir() / "data" / "trainers" / "ta4j.json"); }
boost::json::value table_card(const std::string& table) {
  return json_file(source_dir() / "data" / "cards" / ("ta4j-table-" + table + ".json"));
}
double number(const boost::json::value& v) { return v.to_number<double>(); }

// Whether every member `given` has is in `stored` with the same value (numbers as
// numbers: 20 and 20.0 are the same); the first difference in `why`.
bool holds(const boost::json::value& given, const boost::json::value& stored, const std::string& path,
           std::string& why) {
  if (given.is_number()) {
    if (stored.is_number() && number(given) == number(stored)) return true;
    why = path + ": " + boost::json::serialize(stored) + " stored, " + boost::json::serialize(given) + " given";
    return false;
  }
  if (given.is_object()) {
    if (!stored.is_object()) {
      why = path + ": not an object";
      return false;
    }
    for (const auto& kv : given.as_object()) {
      const std::string at = path.empty() ? std::string(kv.key()) : path + "." + std::string(kv.key());
      const auto* s = stored.as_object().if_contains(kv.key());
      if (s == nullptr) {
        why = at + ": not stored";
        return false;
      }
      if (!holds(kv.value(), *s, at, why)) return false;
    }
    return true;
  }
  if (given.is_array()) {
    if (!stored.is_array() || stored.as_array().size() != given.as_array().size()) {
      why = path + ": " + boost::json::serialize(stored) + " stored, " + boost::json::serialize(given) + " given";
      return false;
    }
    for (std::size_t i = 0; i < given.as_array().size(); ++i) {
      if (!holds(given.as_array()[i], stored.as_array()[i], path + "[" + std::to_string(i) + "]", why)) return false;
    }
    return true;
  }
  if (given == stored) return true;
  why = path + ": " + boost::json::serialize(stored) + " stored, " + boost::json::serialize(given) + " given";
  return false;
}

// A phase of the metrics by name, or null.
const boost::json::object* phase_of(const boost::json::object& metrics, std::string_view name) {
  for (const auto& p : metrics.at("phases").as_array()) {
    if (p.at("name").as_string() == name) return &p.as_object();
  }
  return nullptr;
}

// A card item by its id.
const boost::json::object& item_of(const boost::json::value& card, std::string_view id) {
  for (const auto& i : card.at("items").as_array()) {
    if (i.at("id").as_string() == id) return i.as_object();
  }
  throw std::runtime_error("the card has no item " + std::string(id));
}

// A check of an item by its quantity.
const boost::json::object& check_of(const boost::json::object& item, std::string_view quantity) {
  for (const auto& c : item.at("checks").as_array()) {
    if (c.at("quantity").as_string() == quantity) return c.as_object();
  }
  throw std::runtime_error("the item has no check of " + std::string(quantity));
}

// The simulation request that flies one of a card's flights on a trainer.
boost::json::object flight_request(std::int64_t trainer, std::int64_t seed, const boost::json::value& flight) {
  return {
      {"dynamics", {{"kind", "trainer"}, {"trainer_id", trainer}, {"seed", seed}, {"loading", flight.at("loading")}}},
      {"start", flight.at("start")},
      {"script", flight.at("steps")},
      {"duration_s", flight.at("duration_s")},
      {"stop_after_recovery_s", flight.at("stop_after_recovery_s")}};
}

// A CSV history: the header's columns and the rows' fields (no field of a trainer's
// history is quoted).
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::runtime_error("no column " + name);
    return static_cast<std::size_t>(it - columns.begin());
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t comma; (comma = line.find(',', from)) != std::string::npos; from = comma + 1) {
    out.push_back(line.substr(from, comma - from));
  }
  out.push_back(line.substr(from));
  return out;
}

Csv parse_csv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  if (std::getline(in, line)) csv.columns = split(line);
  while (std::getline(in, line)) {
    if (!line.empty()) csv.rows.push_back(split(line));
  }
  return csv;
}

class TrainerServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>("rotaryd-trainers");
    daemon_ = std::make_unique<DaemonProcess>(dir_->path() / "var");
    daemon_->start();
  }
  static void TearDownTestSuite() {
    if (daemon_ && daemon_->running()) {
      daemon_->signal(SIGTERM);
      EXPECT_EQ(daemon_->wait(), 0) << daemon_->output();
    }
    daemon_.reset();
    dir_.reset();
    ta4j_id_.reset();
    gtm_id_.reset();
    generated_.reset();
  }
  void SetUp() override { ASSERT_TRUE(daemon_ && daemon_->running()) << "rotaryd is not serving"; }

  static client::HttpClient client_for(const std::string& role) {
    client::HttpClient c(daemon_->url());
    c.set_bearer_token(daemon_->token(role));
    return c;
  }
  static boost::json::value json_of(const client::HttpResponse& r) { return boost::json::parse(r.body); }

  // A problem answer whose `field` names the member.
  static void expect_field_problem(const client::HttpResponse& r, int status, const std::string& field,
                                   const std::string& what) {
    EXPECT_EQ(r.status, status) << what << "\n" << r.body;
    EXPECT_EQ(r.header("content-type").value_or(""), "application/problem+json") << what;
    if (r.status != status) return;
    const auto v = boost::json::parse(r.body);
    EXPECT_EQ(v.at("status").as_int64(), status) << what;
    if (!field.empty()) {
      const auto* f = v.as_object().if_contains("field");
      ASSERT_NE(f, nullptr) << what << ": no field in " << r.body;
      EXPECT_EQ(f->as_string(), field) << what << "\n" << r.body;
    }
  }

  static std::vector<boost::json::value> trainers_listed() {
    auto c = client_for("engineer");
    const auto r = c.get("/api/v1/trainers");
    EXPECT_EQ(r.status, 200) << r.body;
    const auto v = json_of(r);
    const auto& a = v.at("trainers").as_array();
    return {a.begin(), a.end()};
  }
  static std::size_t simulations_stored() {
    auto c = client_for("engineer");
    const auto r = c.get("/api/v1/simulations?limit=1000");
    EXPECT_EQ(r.status, 200) << r.body;
    return json_of(r).at("simulations").as_array().size();
  }

  // data/trainers/ta4j.json, stored once by an operator.
  static std::int64_t ta4j() {
    if (ta4j_id_) return *ta4j_id_;
    auto ops = client_for("operator");
    const auto r = ops.post_json("/api/v1/trainers", read_text(source_dir() / "data" / "trainers" / "ta4j.json"));
    if (r.status != 201) {
      ADD_FAILURE() << "storing data/trainers/ta4j.json: " << r.status << " " << r.body;
      return 0;
    }
    ta4j_id_ = json_of(r).at("id").as_int64();
    ta4j_location_ = r.header("location").value_or("");
    return *ta4j_id_;
  }

  // Until the simulation is neither queued nor running.
  static boost::json::object wait_simulation(std::int64_t id, std::chrono::seconds timeout = 60s) {
    auto c = client_for("engineer");
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      auto s = json_of(c.get("/api/v1/simulations/" + std::to_string(id))).as_object();
      const auto& state = s.at("state").as_string();
      if (state != "queued" && state != "running") return s;
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "simulation " << id << " still " << state << " after " << timeout.count() << " s";
        return s;
      }
      std::this_thread::sleep_for(20ms);
    }
  }

  // Submits a trainer flight as an engineer (202) and waits for it to complete.
  static boost::json::object fly(const boost::json::object& request) {
    auto eng = client_for("engineer");
    const auto r = eng.post_json("/api/v1/simulations", boost::json::serialize(request));
    EXPECT_EQ(r.status, 202) << r.body;
    if (r.status != 202) return {{"state", "not submitted"}};
    const auto id = json_of(r).at("id").as_int64();
    EXPECT_EQ(r.header("location").value_or(""), "/api/v1/simulations/" + std::to_string(id));
    auto s = wait_simulation(id);
    EXPECT_EQ(s.at("state"), "completed") << boost::json::serialize(s.at("error"));
    return s;
  }

  // The GTM T2 and its four rotary-balance tables, loaded once by an operator.
  static std::int64_t gtm_aircraft() {
    if (gtm_id_) return *gtm_id_;
    auto ops = client_for("operator");
    const auto r = ops.post_json("/api/v1/aircraft", read_text(gtm_dir() / "aircraft.json"));
    if (r.status != 201) {
      ADD_FAILURE() << "creating the GTM: " << r.status << " " << r.body;
      return 0;
    }
    const auto id = json_of(r).at("id").as_int64();
    for (const char* table :
         {"rb_neutral.csv", "rb_prospin_right.csv", "rb_recovery_right.csv", "rb_rudder_right.csv"}) {
      const auto imported = ops.request("POST", "/api/v1/aircraft/" + std::to_string(id) + "/import?config=complete",
                                        read_text(gtm_dir() / table), "text/csv");
      EXPECT_EQ(imported.status, 201) << table << ": " << imported.body;
    }
    gtm_id_ = id;
    return id;
  }

  // A trainer generated from the GTM's 6-DOF (POST /api/v1/aircraft/{id}/trainer {}),
  // once: the job's answer and what it made.
  struct Generated {
    std::int64_t aircraft = 0;
    std::int64_t job = 0;
    std::string location;
    boost::json::object job_json;
    std::int64_t trainer = 0;
    std::string error;  // why there is no trainer
    double seconds = 0.0;
  };
  static const Generated& generated() {
    if (generated_) return *generated_;
    generated_.emplace();
    auto& g = *generated_;
    g.aircraft = gtm_aircraft();
    auto eng = client_for("engineer");
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = eng.post_json("/api/v1/aircraft/" + std::to_string(g.aircraft) + "/trainer", "{}");
    if (r.status != 202) {
      g.error = "POST /api/v1/aircraft/" + std::to_string(g.aircraft) + "/trainer: " + std::to_string(r.status) + " " +
                r.body;
      return g;
    }
    g.job = json_of(r).at("job_id").as_int64();
    g.location = r.header("location").value_or("");
    const auto deadline = t0 + 120s;
    for (;;) {
      g.job_json = json_of(eng.get("/api/v1/trainer-jobs/" + std::to_string(g.job))).as_object();
      const auto& state = g.job_json.at("state").as_string();
      if (state == "completed") {
        g.trainer = g.job_json.at("trainer_id").as_int64();
        break;
      }
      if (state != "queued" && state != "running") {
        g.error = "trainer job " + std::to_string(g.job) + " " + std::string(state) + ": " +
                  boost::json::serialize(g.job_json.at("error"));
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        g.error = "trainer job " + std::to_string(g.job) + " still " + std::string(state) + " after 120 s";
        break;
      }
      std::this_thread::sleep_for(100ms);
    }
    g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return g;
  }

  // A card's flight flown by its script (seed 3), then its controls every 0.5 s as
  // knots: of surfaces, less the trim's share of the elevator (knots of surfaces fly
  // at trim 0), and of the pilot inputs they are, with the script's trim.
  struct Knots {
    boost::json::array surfaces;
    boost::json::array pilot;
    double recovery_at_s = 0.0;
    [[nodiscard]] boost::json::object request(std::int64_t trainer, const boost::json::value& flight,
                                              const boost::json::array& knots) const {
      boost::json::object r = flight_request(trainer, 3, flight);
      r.erase("script");
      r["controls"] = knots;
      r["recovery_at_s"] = recovery_at_s;
      return r;
    }
  };
  static Knots knots_of(std::int64_t trainer, const boost::json::value& flight) {
    Knots k;
    const auto scripted = fly(flight_request(trainer, 3, flight));
    if (scripted.at("state") != "completed") return k;
    k.recovery_at_s = number(scripted.at("metrics").at("trainer").at("recovery_at_s"));
    auto eng = client_for("engineer");
    const auto csv = parse_csv(
        eng.get("/api/v1/simulations/" + std::to_string(scripted.at("id").as_int64()) + "/history?format=csv").body);
    const auto p = ta4j_parameters();
    const auto& g = p.at("gearing");
    const double de_max = number(g.at("elevator_max_deg"));
    const double da_max = number(g.at("aileron_max_deg"));
    const double dr_max = number(g.at("rudder_max_deg"));
    const double trim = number(flight.at("start").at("trim_deg"));
    const double trim_de = trim * number(g.at("elevator_per_trim_deg"));
    const auto t_col = csv.column("t_s");
    const auto de_col = csv.column("de_deg");
    const auto da_col = csv.column("da_deg");
    const auto dr_col = csv.column("dr_deg");
    double last = -1.0;
    for (const auto& row : csv.rows) {
      const double t = std::stod(row[t_col]);
      if (t < last + 0.5 - 1e-9) continue;
      last = t;
      const double de = std::clamp(std::stod(row[de_col]) + trim_de, -de_max, de_max);
      const double da = std::clamp(std::stod(row[da_col]), -da_max, da_max);
      const double dr = std::clamp(std::stod(row[dr_col]), -dr_max, dr_max);
      k.surfaces.push_back({{"t_s", t}, {"de_deg", de}, {"da_deg", da}, {"dr_deg", dr}});
      k.pilot.push_back({{"t_s", t},
                         {"stick_longitudinal", -de / de_max},
                         {"stick_lateral", -da / da_max},
                         {"rudder", -dr / dr_max},
                         {"trim_deg", trim}});
    }
    return k;
  }

  inline static std::unique_ptr<TempDir> dir_;
  inline static std::unique_ptr<DaemonProcess> daemon_;
  inline static std::optional<std::int64_t> ta4j_id_;
  inline static std::string ta4j_location_;
  inline static std::optional<std::int64_t> gtm_id_;
  inline static std::optional<Generated> generated_;
};

// 1. Stored by an operator (not an engineer), listed, and read back as given.
TEST_F(TrainerServiceTest, AParameterSetIsStoredByAnOperatorAndReadBackAsGiven) {
  auto eng = client_for("engineer");
  const std::string text = read_text(source_dir() / "data" / "trainers" / "ta4j.json");
  const auto before = trainers_listed();
  expect_field_problem(eng.post_json("/api/v1/trainers", text), 403, "", "an engineer may not store a trainer");
  EXPECT_EQ(trainers_listed(), before) << "the refused one is not stored";

  const auto id = ta4j();
  ASSERT_GT(id, 0);
  EXPECT_EQ(ta4j_location_, "/api/v1/trainers/" + std::to_string(id));
  const auto listed = trainers_listed();
  const auto it = std::find_if(listed.begin(), listed.end(), [&](const auto& t) { return t.at("id") == id; });
  ASSERT_NE(it, listed.end()) << "trainer " << id << " is not listed";
  const auto file = ta4j_parameters();
  EXPECT_EQ(it->at("name"), file.at("name"));
  EXPECT_EQ(it->at("normal_flight"), "jet");
  EXPECT_EQ(it->at("generated"), false);
  EXPECT_TRUE(it->at("aircraft_id").is_null());

  const auto r = eng.get("/api/v1/trainers/" + std::to_string(id));
  ASSERT_EQ(r.status, 200) << r.body;
  const auto shown = json_of(r);
  EXPECT_EQ(shown.at("id"), id);
  EXPECT_TRUE(shown.at("provenance").is_null()) << "a trainer written by hand has no provenance";
  EXPECT_TRUE(shown.at("card").is_null());
  const auto& p = shown.at("parameters");
  // Key members one by one …
  const auto& spt = p.at("erect_spin").at("seconds_per_turn").as_array();
  ASSERT_EQ(spt.size(), 2u);
  EXPECT_EQ(number(spt[0]), number(file.at("erect_spin").at("seconds_per_turn").at(0)));
  EXPECT_EQ(number(spt[1]), number(file.at("erect_spin").at("seconds_per_turn").at(1)));
  EXPECT_EQ(number(p.at("entry").at("aoa_units")), number(file.at("entry").at("aoa_units")));
  EXPECT_EQ(number(p.at("mass_case").at("mass_kg")), number(file.at("mass_case").at("mass_kg")));
  EXPECT_EQ(number(p.at("instruments").at("aoa_units_max")), number(file.at("instruments").at("aoa_units_max")));
  EXPECT_EQ(number(p.at("erect_spin").at("alpha_deg").at("mean").at(0)),
            number(file.at("erect_spin").at("alpha_deg").at("mean").at(0)));
  EXPECT_EQ(p.at("normal_flight").at("kind"), "jet");
  const auto& rules = p.at("erect_spin").at("recovery").as_array();
  ASSERT_EQ(rules.size(), file.at("erect_spin").at("recovery").as_array().size());
  EXPECT_EQ(rules[0].at("name"), file.at("erect_spin").at("recovery").at(0).at("name"));
  EXPECT_EQ(rules[0].at("effect"), "recovers");
  // … and every member the file gives, as it gives it (the stored form adds the defaults).
  std::string why;
  EXPECT_TRUE(holds(file, p, "", why)) << why;
}

// 2. Refused field by field, and nothing stored.
TEST_F(TrainerServiceTest, BadParametersAreRefusedNamingTheMemberAndNothingIsStored) {
  auto ops = client_for("operator");
  const auto before = trainers_listed();
  const auto refused = [&](const std::string& what, const std::string& field, auto change) {
    auto doc = ta4j_parameters();
    change(doc.as_object());
    expect_field_problem(ops.post_json("/api/v1/trainers", boost::json::serialize(doc)), 422, field, what);
  };
  refused("a range with lo above hi", "erect_spin.theta_deg.period_s", [](auto& o) {
    o["erect_spin"].as_object()["theta_deg"].as_object()["period_s"] = {3.0, 2.0};
  });
  refused("an unknown member", "colour", [](auto& o) { o["colour"] = "red"; });
  refused("an unknown member deep down", "erect_spin.theta_deg.phase_deg",
          [](auto& o) { o["erect_spin"].as_object()["theta_deg"].as_object()["phase_deg"] = 0; });
  refused("an unknown normal-flight kind", "normal_flight.kind",
          [](auto& o) { o["normal_flight"].as_object()["kind"] = "x"; });
  refused("a recovery rule with an unknown effect", "erect_spin.recovery[0].effect",
          [](auto& o) { o["erect_spin"].as_object()["recovery"].as_array()[0].as_object()["effect"] = "maybe"; });
  refused("no spin mode at all", "erect_spin", [](auto& o) {
    o.erase("erect_spin");
    o.erase("diving_spiral");
  });
  EXPECT_EQ(trainers_listed(), before) << "a refused parameter set is not stored";
}

// 3. Tables A2 and A3 flown for 20 seeds; a bad card or seed count refused.
TEST_F(TrainerServiceTest, TablesA2AndA3PassForTwentySeeds) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  auto eng = client_for("engineer");
  const std::string target = "/api/v1/trainers/" + std::to_string(id) + "/acceptance";
  for (const std::string table : {"a2", "a3"}) {
    const auto card = table_card(table);
    const auto r = eng.post_json(target, boost::json::serialize(boost::json::object{{"card", card}, {"seeds", 20}}));
    ASSERT_EQ(r.status, 200) << table << ": " << r.body;
    const auto v = json_of(r);
    EXPECT_EQ(v.at("passed"), true) << table << ": " << r.body;
    EXPECT_EQ(v.at("trainer_id"), id);
    EXPECT_EQ(v.at("seeds").as_array().size(), 20u);
    EXPECT_EQ(v.at("flights_flown").as_int64(), static_cast<std::int64_t>(card.at("flights").as_object().size() * 20))
        << "each flight once per seed";
    const auto& items = v.at("items").as_array();
    ASSERT_EQ(items.size(), card.at("items").as_array().size()) << table;
    for (const auto& item : items) {
      EXPECT_EQ(item.at("passed"), true) << table << " item " << item.at("item");
      EXPECT_EQ(item.at("seeds_passed").as_int64(), 20) << table << " item " << item.at("item");
      for (const auto& c : item.at("checks").as_array()) {
        EXPECT_EQ(c.at("seeds_passed").as_int64(), 20)
            << table << " item " << item.at("item") << " " << c.at("quantity") << ": "
            << boost::json::serialize(c.as_object().if_contains("first_failure") ? c.at("first_failure") : nullptr);
      }
    }
  }
  // An item on a flight the card does not have.
  auto card = table_card("a2");
  card.at("items").as_array()[3].as_object()["flight"] = "no-such-flight";
  expect_field_problem(
      eng.post_json(target, boost::json::serialize(boost::json::object{{"card", card}, {"seeds", 20}})), 422,
      "card.items[3].flight", "an item naming a missing flight");
  expect_field_problem(
      eng.post_json(target, boost::json::serialize(boost::json::object{{"card", table_card("a2")}, {"seeds", 101}})),
      422, "seeds", "101 seeds");
  expect_field_problem(eng.post_json("/api/v1/trainers/999999/acceptance",
                                     boost::json::serialize(boost::json::object{{"card", table_card("a2")}})),
                       404, "", "an unknown trainer");
}

// 4. A trainer flight as a simulation: Table A2's classic right spin, seed 3.
TEST_F(TrainerServiceTest, AScriptedTrainerFlightSpinsAsTableA2Says) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  const auto a2 = table_card("a2");
  const auto& spin_check = check_of(item_of(a2, "2"), "seconds_per_turn");
  const double spt_min = number(spin_check.at("min"));
  const double spt_max = number(spin_check.at("max"));
  ASSERT_EQ(spt_min, 3.5);
  ASSERT_EQ(spt_max, 4.0);
  const double turns_max = number(check_of(item_of(a2, "3"), "turns_to_recover").at("max"));
  ASSERT_EQ(turns_max, 1.5);

  auto ops = client_for("operator");
  const auto request = flight_request(id, 3, a2.at("flights").at("classic-right"));
  expect_field_problem(ops.post_json("/api/v1/simulations", boost::json::serialize(request)), 403, "",
                       "an operator may not fly");
  const auto sim = fly(request);
  ASSERT_EQ(sim.at("state"), "completed");
  const auto sim_id = sim.at("id").as_int64();
  EXPECT_EQ(sim.at("trainer_id"), id);
  EXPECT_TRUE(sim.at("aircraft_id").is_null()) << "the TA-4J trainer has no aircraft";
  const auto& m = sim.at("metrics").as_object();
  const auto& t = m.at("trainer").as_object();
  EXPECT_EQ(t.at("mode"), "erect_spin");
  EXPECT_EQ(t.at("side"), "right") << "full right rudder";
  EXPECT_EQ(t.at("trainer_id"), id);
  EXPECT_EQ(t.at("seed").to_number<std::int64_t>(), 3);
  EXPECT_EQ(t.at("uncovered_controls"), false);
  ASSERT_TRUE(t.at("departure_at_s").is_number());
  ASSERT_TRUE(t.at("recovery_at_s").is_number());
  EXPECT_LT(number(t.at("departure_at_s")), number(t.at("recovery_at_s")));
  const auto* developed = phase_of(m, "developed");
  ASSERT_NE(developed, nullptr) << boost::json::serialize(m);
  ASSERT_TRUE(developed->at("seconds_per_turn").is_number());
  const double spt = number(developed->at("seconds_per_turn"));
  EXPECT_GE(spt, spt_min);
  EXPECT_LE(spt, spt_max);
  ASSERT_TRUE(m.at("turns_to_recover").is_number()) << "the classic spin recovers";
  EXPECT_GT(number(m.at("turns_to_recover")), 0.0);
  EXPECT_LE(number(m.at("turns_to_recover")), turns_max);

  // The history: the trainer's five columns, the phase as names.
  auto eng = client_for("engineer");
  const auto h = eng.get("/api/v1/simulations/" + std::to_string(sim_id) + "/history?format=csv");
  ASSERT_EQ(h.status, 200) << h.body;
  EXPECT_EQ(h.header("content-type").value_or(""), "text/csv; charset=utf-8");
  const auto csv = parse_csv(h.body);
  for (const char* c : {"phase", "aoa_units", "ias_kt", "altitude_ft", "turn_needle"}) {
    EXPECT_NE(std::find(csv.columns.begin(), csv.columns.end(), c), csv.columns.end()) << "no column " << c;
  }
  ASSERT_EQ(static_cast<std::int64_t>(csv.rows.size()), sim.at("rows").as_int64());
  const auto phase = csv.column("phase");
  const auto aoa = csv.column("aoa_units");
  const auto needle = csv.column("turn_needle");
  const auto h_ft = csv.column("altitude_ft");
  const auto h_m = csv.column("altitude_m");
  const double aoa_max = number(ta4j_parameters().at("instruments").at("aoa_units_max"));
  const std::set<std::string> known{"normal", "gyration", "entry", "developed", "recovery"};
  std::set<std::string> seen;
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.columns.size());
    seen.insert(row[phase]);
    EXPECT_TRUE(known.contains(row[phase])) << "phase '" << row[phase] << "'";
    const double units = std::stod(row[aoa]);
    EXPECT_GE(units, 0.0);
    EXPECT_LE(units, aoa_max) << "the AOA indicator pegs at its maximum";
    if (row[phase] == "developed") {
      EXPECT_EQ(units, aoa_max) << "pegged at 30 units in the developed spin";
    }
    EXPECT_LE(std::abs(std::stod(row[needle])), 1.0);
    EXPECT_NEAR(std::stod(row[h_ft]) * 0.3048, std::stod(row[h_m]), 1e-6);
  }
  for (const char* p : {"normal", "entry", "developed", "recovery"}) EXPECT_TRUE(seen.contains(p)) << "no " << p;

  // A plain spin test card against the flight.
  const boost::json::object card{
      {"name", "TA-4J developed spin"},
      {"items",
       {{{"test_item", "seconds per turn (Table A2 item 2)"},
         {"phase", "developed"},
         {"checks", {{{"quantity", "seconds_per_turn"}, {"min", spt_min}, {"max", spt_max}}}}}}}};
  const auto c = eng.post_json("/api/v1/simulations/" + std::to_string(sim_id) + "/card", boost::json::serialize(card));
  ASSERT_EQ(c.status, 200) << c.body;
  const auto result = json_of(c);
  EXPECT_EQ(result.at("passed"), true) << c.body;
  EXPECT_NEAR(number(result.at("items").at(0).at("checks").at(0).at("measured")), spt, 1e-9)
      << "the card measures what the metrics say";
}

// 4. The same flight as knots in time: of surface deflections (the 6-DOF's form) and
// of pilot inputs; a knot that gives both is refused.
TEST_F(TrainerServiceTest, ATrainerFlightMayBeGivenAsKnots) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  const auto flight = table_card("a2").at("flights").at("classic-right");
  const auto k = knots_of(id, flight);
  ASSERT_GT(k.surfaces.size(), 100u);

  // Surfaces: accepted and flown.
  const auto by_surfaces = fly(k.request(id, flight, k.surfaces));
  ASSERT_EQ(by_surfaces.at("state"), "completed");
  EXPECT_EQ(by_surfaces.at("trainer_id"), id);
  EXPECT_GT(by_surfaces.at("rows").as_int64(), 100);
  EXPECT_TRUE(by_surfaces.at("metrics").at("trainer").is_object());

  // Pilot inputs with the script's trim: the same spin as the script's.
  const auto by_pilot = fly(k.request(id, flight, k.pilot));
  ASSERT_EQ(by_pilot.at("state"), "completed");
  const auto& m = by_pilot.at("metrics").as_object();
  EXPECT_EQ(m.at("trainer").at("mode"), "erect_spin");
  const auto* developed = phase_of(m, "developed");
  ASSERT_NE(developed, nullptr) << boost::json::serialize(m);
  ASSERT_TRUE(developed->at("seconds_per_turn").is_number());
  EXPECT_GE(number(developed->at("seconds_per_turn")), 3.5);
  EXPECT_LE(number(developed->at("seconds_per_turn")), 4.0);
  ASSERT_TRUE(m.at("turns_to_recover").is_number());
  EXPECT_LE(number(m.at("turns_to_recover")), 1.5);

  // A knot with a surface and a pilot input: refused, naming the knot; nothing queued.
  auto eng = client_for("engineer");
  const auto stored = simulations_stored();
  boost::json::array both = k.surfaces;
  both[1].as_object()["stick_longitudinal"] = 0.2;
  expect_field_problem(eng.post_json("/api/v1/simulations", boost::json::serialize(k.request(id, flight, both))), 422,
                       "controls[1]", "de_deg and stick_longitudinal in one knot");
  EXPECT_EQ(simulations_stored(), stored);
}

// 4. Knots of surfaces are flown as given: where a knot's value is held (the knots
// before and after it the same), the history's surfaces are the knot's.
TEST_F(TrainerServiceTest, KnotsOfSurfacesAreFlownAsGivenWhereTheyAreHeld) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  const auto flight = table_card("a2").at("flights").at("classic-right");
  const auto k = knots_of(id, flight);
  const auto by_surfaces = fly(k.request(id, flight, k.surfaces));
  ASSERT_EQ(by_surfaces.at("state"), "completed");
  auto eng = client_for("engineer");
  const auto flown = parse_csv(
      eng.get("/api/v1/simulations/" + std::to_string(by_surfaces.at("id").as_int64()) + "/history?format=csv").body);
  ASSERT_EQ(static_cast<std::int64_t>(flown.rows.size()), by_surfaces.at("rows").as_int64());
  const auto t_col = flown.column("t_s");
  std::size_t compared = 0;
  for (std::size_t i = 1; i + 1 < k.surfaces.size(); ++i) {
    const auto held = [&](const char* key) {
      return number(k.surfaces[i - 1].at(key)) == number(k.surfaces[i].at(key)) &&
             number(k.surfaces[i + 1].at(key)) == number(k.surfaces[i].at(key));
    };
    if (!held("de_deg") || !held("da_deg") || !held("dr_deg")) continue;
    const double t = number(k.surfaces[i].at("t_s"));
    const auto row = std::find_if(flown.rows.begin(), flown.rows.end(),
                                  [&](const auto& r) { return std::abs(std::stod(r[t_col]) - t) < 1e-6; });
    if (row == flown.rows.end()) continue;
    for (const char* surface : {"de_deg", "da_deg", "dr_deg"}) {
      EXPECT_NEAR(std::stod((*row)[flown.column(surface)]), number(k.surfaces[i].at(surface)), 1e-6)
          << surface << " at t " << t;
    }
    ++compared;
  }
  EXPECT_GE(compared, 10u) << "the pro-spin controls are held for many knots";
}

// 5. A trainer generated from the GTM T2's 6-DOF reproduces it.
TEST_F(TrainerServiceTest, ATrainerGeneratedFromTheGtmSixDofReproducesIt) {
  const auto& g = generated();
  ASSERT_GT(g.trainer, 0) << g.error;
  EXPECT_EQ(g.location, "/api/v1/trainer-jobs/" + std::to_string(g.job));
  EXPECT_LT(g.seconds, 120.0);
  EXPECT_EQ(g.job_json.at("aircraft_id"), g.aircraft);
  EXPECT_TRUE(g.job_json.at("error").is_null());

  auto eng = client_for("engineer");
  const auto r = eng.get("/api/v1/trainers/" + std::to_string(g.trainer));
  ASSERT_EQ(r.status, 200) << r.body;
  const auto v = json_of(r);
  EXPECT_EQ(v.at("normal_flight"), "sixdof");
  EXPECT_EQ(v.at("generated"), true);
  EXPECT_EQ(v.at("aircraft_id"), g.aircraft);
  const auto& p = v.at("parameters");
  EXPECT_EQ(p.at("normal_flight").at("kind"), "sixdof");
  EXPECT_EQ(p.at("normal_flight").at("aircraft_id"), g.aircraft);

  const auto& prov = v.at("provenance");
  ASSERT_TRUE(prov.is_object()) << r.body;
  EXPECT_EQ(prov.at("reproduces"), true) << boost::json::serialize(prov.at("residuals"));
  EXPECT_EQ(prov.at("acceptance").at("passed"), true) << boost::json::serialize(prov.at("acceptance"));
  // Every residual within, by its own figures against the issue's tolerances.
  std::set<std::string> spin_quantities;
  std::set<std::string> recovered_flights;
  for (const auto& x : prov.at("residuals").as_array()) {
    const std::string what = boost::json::serialize(x);
    EXPECT_EQ(x.at("within"), true) << what;
    const auto& q = x.at("quantity").as_string();
    if (x.at("flight") == "spin") spin_quantities.emplace(q);
    if (q == "recovered" || q == "beyond_data") continue;
    ASSERT_TRUE(x.at("sixdof").is_number() && x.at("trainer").is_number()) << what;
    const double six = number(x.at("sixdof"));
    const double tr = number(x.at("trainer"));
    if (q == "seconds_per_turn") {
      EXPECT_EQ(x.at("relative"), true) << what;
      EXPECT_LE(std::abs(tr - six) / six, 0.10) << what;
    } else if (q == "alpha_mean_deg") {
      EXPECT_LE(std::abs(tr - six), 3.0) << what;
    } else if (q == "theta_mean_deg") {
      EXPECT_LE(std::abs(tr - six), 5.0) << what;
    } else if (q == "turns_to_recover") {
      EXPECT_LE(std::abs(tr - six), 0.5) << what;
      recovered_flights.emplace(x.at("flight").as_string());
    } else {
      ADD_FAILURE() << "a residual of an unknown quantity: " << what;
    }
  }
  EXPECT_EQ(spin_quantities, (std::set<std::string>{"seconds_per_turn", "alpha_mean_deg", "theta_mean_deg"}));
  EXPECT_FALSE(recovered_flights.empty()) << "some combination recovers on the GTM";

  // Every combination of the plan, with its senses relative to the spin and an effect.
  struct Combination {
    const char* name;
    const char* rudder;
    const char* lateral;
    const char* longitudinal;
  };
  const Combination plan[] = {{"recovery controls", "against", "neutral", "forward"},
                              {"all neutral", "neutral", "neutral", "neutral"},
                              {"rudder only", "against", "neutral", "neutral"},
                              {"elevator only", "neutral", "neutral", "forward"},
                              {"aileron with the spin", "neutral", "with", "neutral"},
                              {"aileron against the spin", "neutral", "against", "neutral"}};
  const auto& rules = p.at("erect_spin").at("recovery").as_array();
  const auto& sims = prov.at("simulations").as_object();
  for (const auto& k : plan) {
    const auto rule = std::find_if(rules.begin(), rules.end(), [&](const auto& x) { return x.at("name") == k.name; });
    ASSERT_NE(rule, rules.end()) << "no rule for " << k.name;
    EXPECT_EQ(rule->at("rudder"), k.rudder) << k.name;
    EXPECT_EQ(rule->at("lateral"), k.lateral) << k.name;
    EXPECT_EQ(rule->at("longitudinal"), k.longitudinal) << k.name;
    const auto& effect = rule->at("effect").as_string();
    EXPECT_TRUE(effect == "recovers" || effect == "continues" || effect == "not_covered") << k.name << ": " << effect;
    EXPECT_EQ(effect == "recovers", rule->as_object().contains("turns")) << k.name;
    EXPECT_EQ(effect == "recovers", recovered_flights.contains(k.name))
        << k.name << ": a recovering rule is the one whose 6-DOF flight recovered";
    EXPECT_TRUE(sims.contains(k.name)) << k.name << ": the GTM database covers every combination, each is flown";
  }
  // Each of its flights is a stored, completed 6-DOF simulation of the aircraft.
  EXPECT_EQ(sims.size(), 7u) << "the spin and six recoveries";
  EXPECT_EQ(g.job_json.at("simulations"), prov.at("simulations"));
  for (const auto& kv : sims) {
    const auto s = eng.get("/api/v1/simulations/" + std::to_string(kv.value().as_int64()));
    ASSERT_EQ(s.status, 200) << kv.key();
    const auto sv = json_of(s);
    EXPECT_EQ(sv.at("state"), "completed") << kv.key();
    EXPECT_EQ(sv.at("aircraft_id"), g.aircraft) << kv.key();
  }
}

// 5. … and passes the card written for it from its 6-DOF flights, for 20 seeds.
TEST_F(TrainerServiceTest, AGeneratedTrainerPassesItsOwnCardForTwentySeeds) {
  const auto& g = generated();
  ASSERT_GT(g.trainer, 0) << g.error;
  auto eng = client_for("engineer");
  const auto r = eng.post_json("/api/v1/trainers/" + std::to_string(g.trainer) + "/acceptance",
                               R"({"card": "generated", "seeds": 20})");
  ASSERT_EQ(r.status, 200) << r.body;
  const auto v = json_of(r);
  EXPECT_EQ(v.at("passed"), true) << r.body;
  EXPECT_EQ(v.at("seeds").as_array().size(), 20u);
  ASSERT_FALSE(v.at("items").as_array().empty());
  for (const auto& item : v.at("items").as_array()) {
    EXPECT_EQ(item.at("seeds_passed").as_int64(), 20) << boost::json::serialize(item);
  }
  // A trainer written by hand has no card of its own.
  const auto ta = ta4j();
  ASSERT_GT(ta, 0);
  expect_field_problem(
      eng.post_json("/api/v1/trainers/" + std::to_string(ta) + "/acceptance", R"({"card": "generated"})"), 422, "card",
      "the TA-4J has no generated card");
}

// 5. A bad generation request is refused before anything is queued.
TEST_F(TrainerServiceTest, ABadGenerationRequestIsRefused) {
  const auto aircraft = gtm_aircraft();
  ASSERT_GT(aircraft, 0);
  auto eng = client_for("engineer");
  const std::string target = "/api/v1/aircraft/" + std::to_string(aircraft) + "/trainer";
  const auto stored = simulations_stored();
  expect_field_problem(eng.post_json(target, R"({"direction": "up"})"), 422, "direction", "direction up");
  expect_field_problem(eng.post_json("/api/v1/aircraft/999999/trainer", "{}"), 404, "", "an unknown aircraft");
  auto ops = client_for("operator");
  expect_field_problem(ops.post_json(target, "{}"), 403, "", "an operator may not generate");
  EXPECT_EQ(simulations_stored(), stored) << "no 6-DOF flight was queued";
}

// 6. After a restart on the same data directory the trainers are there and fly the
// same flights.
TEST_F(TrainerServiceTest, TrainersSurviveARestartAndStillFly) {
  const auto id = ta4j();
  ASSERT_GT(id, 0);
  const auto flight = table_card("a2").at("flights").at("classic-right");
  const auto before = fly(flight_request(id, 3, flight));
  ASSERT_EQ(before.at("state"), "completed");
  const auto listed = trainers_listed();
  const auto shown = json_of(client_for("engineer").get("/api/v1/trainers/" + std::to_string(id)));

  daemon_->signal(SIGTERM);
  ASSERT_EQ(daemon_->wait(), 0) << daemon_->output();
  daemon_->start();

  EXPECT_EQ(trainers_listed(), listed);
  EXPECT_EQ(json_of(client_for("engineer").get("/api/v1/trainers/" + std::to_string(id))), shown);
  const auto after = fly(flight_request(id, 3, flight));
  ASSERT_EQ(after.at("state"), "completed");
  EXPECT_EQ(after.at("metrics").at("trainer").at("mode"), "erect_spin");
  EXPECT_EQ(after.at("metrics"), before.at("metrics")) << "the same seed and controls give the same flight";
}

}  // namespace rotary::test::trainer_api

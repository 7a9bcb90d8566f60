#pragma once
// The trainer service tests' shared part: one rotaryd for the suite, the TA-4J and the
// GTM loaded once, the generated trainer made once, and the helpers that read them.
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

#include "tests/integration/csv_history.hpp"
#include "tests/support/daemon_process.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/client/http_client.hpp"

namespace rotary::test::trainer_api {

using namespace std::chrono_literals;

inline boost::json::value json_file(const std::filesystem::path& p) { return boost::json::parse(read_text(p)); }
inline boost::json::value ta4j_parameters() { return json_file(source_dir() / "data" / "trainers" / "ta4j.json"); }
inline boost::json::value table_card(const std::string& table) {
  return json_file(source_dir() / "data" / "cards" / ("ta4j-table-" + table + ".json"));
}
inline double number(const boost::json::value& v) { return v.to_number<double>(); }

// Whether every member `given` has is in `stored` with the same value (numbers as
// numbers: 20 and 20.0 are the same); the first difference in `why`.
inline bool holds(const boost::json::value& given, const boost::json::value& stored, const std::string& path,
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
inline const boost::json::object* phase_of(const boost::json::object& metrics, std::string_view name) {
  for (const auto& p : metrics.at("phases").as_array()) {
    if (p.at("name").as_string() == name) return &p.as_object();
  }
  return nullptr;
}

// A card item by its id.
inline const boost::json::object& item_of(const boost::json::value& card, std::string_view id) {
  for (const auto& i : card.at("items").as_array()) {
    if (i.at("id").as_string() == id) return i.as_object();
  }
  throw std::runtime_error("the card has no item " + std::string(id));
}

// A check of an item by its quantity.
inline const boost::json::object& check_of(const boost::json::object& item, std::string_view quantity) {
  for (const auto& c : item.at("checks").as_array()) {
    if (c.at("quantity").as_string() == quantity) return c.as_object();
  }
  throw std::runtime_error("the item has no check of " + std::string(quantity));
}

// The simulation request that flies one of a card's flights on a trainer.
inline boost::json::object flight_request(std::int64_t trainer, std::int64_t seed, const boost::json::value& flight) {
  return {
      {"dynamics", {{"kind", "trainer"}, {"trainer_id", trainer}, {"seed", seed}, {"loading", flight.at("loading")}}},
      {"start", flight.at("start")},
      {"script", flight.at("steps")},
      {"duration_s", flight.at("duration_s")},
      {"stop_after_recovery_s", flight.at("stop_after_recovery_s")}};
}

using test::Csv;
using test::parse_csv;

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

}  // namespace rotary::test::trainer_api

// The TA-4J parameters (data/trainers/ta4j.json) against Tables A2 and A3 (issue 16).
#include <gtest/gtest.h>

#include <boost/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "server/trainers/trainer_card_json.hpp"
#include "server/trainers/trainer_json.hpp"

namespace rotary::ta4j_acceptance {
namespace {

boost::json::value load(const std::string& rel) {
  std::ifstream f(std::filesystem::path(ROTARY_SOURCE_DIR) / rel);
  std::stringstream ss;
  ss << f.rdbuf();
  return boost::json::parse(ss.str());
}

std::vector<std::uint64_t> seeds(int n) {
  std::vector<std::uint64_t> s;
  for (int i = 1; i <= n; ++i) s.push_back(static_cast<std::uint64_t>(i));
  return s;
}

void expect_passes(const std::string& card_file) {
  const auto doc = trainers::read_trainer(load("data/trainers/ta4j.json"));
  const auto card = trainers::read_trainer_card(load(card_file));
  analysis::TrainerContext ctx;
  ctx.parameters = &doc.parameters;
  const auto r = analysis::run_acceptance(ctx, card, seeds(20));
  for (const auto& item : r.items) {
    for (const auto& c : item.checks) {
      EXPECT_EQ(c.seeds_passed, 20) << card_file << " item " << item.id << " " << c.check.quantity << " measured "
                                    << c.measured_min.value_or(-999) << ".." << c.measured_max.value_or(-999) << " "
                                    << c.first_failure;
    }
  }
  EXPECT_TRUE(r.passed);
}

TEST(Ta4jAcceptance, TableA2PassesForTwentySeeds) { expect_passes("data/cards/ta4j-table-a2.json"); }
TEST(Ta4jAcceptance, TableA3PassesForTwentySeeds) { expect_passes("data/cards/ta4j-table-a3.json"); }

}  // namespace
}  // namespace rotary::ta4j_acceptance

namespace rotary::ta4j_acceptance {
// ROTARY_TRAINER_DUMP=flight-name[:seed] writes that flight of the A2 card as CSV to
// /tmp/trainer-flight.csv (a look at a flight while tuning; no assertion).
TEST(Ta4jAcceptance, DumpAFlightWhenAsked) {
  const char* want = std::getenv("ROTARY_TRAINER_DUMP");
  if (want == nullptr) GTEST_SKIP() << "set ROTARY_TRAINER_DUMP=flight[:seed][:card]";
  std::string name = want, card_file = "data/cards/ta4j-table-a2.json";
  std::uint64_t seed = 1;
  if (auto c = name.find(':'); c != std::string::npos) {
    seed = std::stoull(name.substr(c + 1));
    name = name.substr(0, c);
  }
  if (std::getenv("ROTARY_TRAINER_CARD")) card_file = std::getenv("ROTARY_TRAINER_CARD");
  const auto doc = trainers::read_trainer(load("data/trainers/ta4j.json"));
  const auto card = trainers::read_trainer_card(load(card_file));
  analysis::TrainerContext ctx;
  ctx.parameters = &doc.parameters;
  const auto f = analysis::fly_spec(ctx, card.flights.at(name), seed);
  std::ofstream out("/tmp/trainer-flight.csv");
  out << "t,phase,phi,theta,psi,alpha,ias,alt_ft,rate,nz,de,da,dr\n";
  for (const auto& r : f.rows) {
    out << r.row.t_s << ',' << analysis::trainer_phase_name(r.phase) << ',' << r.row.phi_deg << ',' << r.row.theta_deg
        << ',' << r.row.psi_deg << ',' << r.row.alpha_deg << ',' << r.ias_kt << ',' << r.altitude_ft << ','
        << r.row.omega_rad_s * 57.29578 << ',' << r.row.load_factor << ',' << r.row.controls.de_deg << ','
        << r.row.controls.da_deg << ',' << r.row.controls.dr_deg << '\n';
  }
  for (const auto& e : f.events) std::cout << e.t_s << " " << e.kind << " " << e.detail << "\n";
  const auto m = analysis::trainer_metrics(f);
  for (const auto& p : m.phases) {
    std::cout << p.name << " " << p.start_s << ".." << p.end_s << " turns " << p.turns << " spt "
              << p.seconds_per_turn.value_or(-1) << " phi amp " << p.phi_deg.amplitude << "\n";
  }
  std::cout << "turns to recover " << m.turns_to_recover.value_or(-1) << "\n";
}
}  // namespace rotary::ta4j_acceptance

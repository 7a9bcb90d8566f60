#pragma once
// What the trainer model tests share: the TA-4J, its contexts and controls, and flights
// stepped to a departure or a developed spin.
#include <algorithm>
#include <bit>
#include <boost/json.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>
#include "analysis/aircraft/units.hpp"
#include "analysis/simulation/spin_metrics.hpp"
#include "analysis/trainer/trainer_flight.hpp"
#include "analysis/trainer/trainer_model.hpp"
#include "server/trainers/trainer_json.hpp"
#include "tests/unit/trainers/trainer_test_data.hpp"

namespace rotary::trainer_model_tests {

using analysis::FlightDraws;
using analysis::ModeParameters;
using analysis::PilotControls;
using analysis::RecoveryRule;
using analysis::SpinModeKind;
using analysis::TrainerContext;
using analysis::TrainerParameters;
using analysis::TrainerPhase;
using analysis::TrainerStart;
using analysis::TrainerState;

inline constexpr double dt = 1.0 / 60.0;  // the frame the cards fly (trainer_acceptance.hpp)
inline constexpr double a2_trim_deg = 4.0;

using trainer_test::load_json;

inline const TrainerParameters& ta4j() { return trainer_test::ta4j_document().parameters; }

inline const ModeParameters& erect() { return *ta4j().erect_spin; }
inline const ModeParameters& spiral() { return *ta4j().diving_spiral; }

// Table A1: two tanks with 3000 lb (the classic erect spin) unless said otherwise.
inline TrainerContext context(bool tanks = true, double fuel_lb = 3000.0) {
  TrainerContext c;
  c.parameters = &ta4j();
  c.loading.tanks = tanks;
  c.loading.external_fuel_lb = fuel_lb;
  return c;
}

inline PilotControls controls(double longitudinal, double lateral, double rudder, double trim_deg = a2_trim_deg) {
  PilotControls c;
  c.stick_longitudinal = longitudinal;
  c.stick_lateral = lateral;
  c.rudder = rudder;
  c.trim_deg = trim_deg;
  return c;
}

// Table A2 item 1: full rudder toward the spin (side k), stick full aft.
inline PilotControls pro_spin(double k, double trim_deg = a2_trim_deg) { return controls(1.0, 0.0, k, trim_deg); }
// Table A2 item 3: rudder against, lateral stick with the spin, stick neutral.
inline PilotControls optimum(double k) { return controls(0.0, k, -k); }

inline double wrap_deg(double a) { return -std::remainder(-a, 360.0); }

// Table A1's start, then the pro-spin controls held until the departure (the AOA
// indicator reaching entry.aoa_units with the rudder over).
inline TrainerState depart(const TrainerContext& ctx, std::uint64_t seed, double k, double trim_deg = a2_trim_deg,
                           PilotControls c = {}) {
  TrainerStart st;
  st.trim_deg = trim_deg;
  TrainerState s = analysis::start_trainer(ctx, st, seed);
  if (c.rudder == 0.0 && c.stick_lateral == 0.0) c = pro_spin(k, trim_deg);
  for (int i = 0; i < 60 * 60 && s.phase == TrainerPhase::normal; ++i) analysis::step_trainer(ctx, s, c, dt);
  if (s.phase == TrainerPhase::normal) throw std::runtime_error("no departure in a minute");
  return s;
}

// … and held until the spin is developed.
inline TrainerState developed(const TrainerContext& ctx, std::uint64_t seed, double k) {
  TrainerState s = depart(ctx, seed, k);
  for (int i = 0; i < 60 * 60 && s.phase == TrainerPhase::entry; ++i) analysis::step_trainer(ctx, s, pro_spin(k), dt);
  if (s.phase != TrainerPhase::developed) throw std::runtime_error("the spin did not develop in a minute");
  return s;
}

inline void step_for(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double seconds) {
  const auto n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) analysis::step_trainer(ctx, s, c, dt);
}

// ω_dev = 360/(s per turn), this flight's draw (Table A2 item 2).
inline double spin_rate_deg_s(const ModeParameters& m, const FlightDraws& d) {
  return 360.0 / m.seconds_per_turn.at(d.seconds_per_turn);
}

}  // namespace rotary::trainer_model_tests

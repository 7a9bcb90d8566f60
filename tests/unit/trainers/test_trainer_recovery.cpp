// The spin trainer's recovery (Eqs. 7–10), departure and loading (Tables A1–A3),
// determinism, symmetry and state, stepped frame by frame on the TA-4J parameters;
// tolerances as in test_trainer_model.cpp: from the equations, not the printout.
#include <gtest/gtest.h>

#include <boost/json.hpp>

#include <algorithm>
#include <bit>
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

#include "tests/unit/trainers/trainer_model_support.hpp"

namespace rotary::trainer_model_tests {

// --- Recovery (Eqs. 7–10) ------------------------------------------------------------

struct RuleControls {
  std::size_t rule;
  double longitudinal, lateral, rudder;  // for a right spin (× ksign)
};

// The erect rules that recover in turns and a combination that picks each.
const std::vector<RuleControls>& erect_recoveries() {
  static const std::vector<RuleControls> v{
      {0, 0.0, 1.0, -1.0},  // optimum: rudder against, aileron with
      {1, 0.0, 1.0, 0.0},   // aileron toward the spin
      {2, 0.0, 0.0, -1.0},  // rudder against, aileron neutral
      {3, 0.0, 0.0, 0.0},   // all neutral
  };
  return v;
}

TEST(TrainerRecovery, RuleSelectionReadsControlSensesAtAThirdOfTravel) {
  const ModeParameters& m = erect();
  for (const double k : {1.0, -1.0}) {
    for (const auto& rc : erect_recoveries()) {
      const RecoveryRule* r = analysis::recovery_rule(m, controls(rc.longitudinal, k * rc.lateral, k * rc.rudder), k);
      ASSERT_NE(r, nullptr);
      EXPECT_EQ(r, &m.recovery[rc.rule]) << m.recovery[rc.rule].name;
    }
    // Just over a third of travel is deflected, just under is neutral.
    EXPECT_EQ(analysis::recovery_rule(m, controls(0.0, k * 0.34, -k * 0.34), k), &m.recovery[0]);
    EXPECT_EQ(analysis::recovery_rule(m, controls(0.0, k * 0.32, -k * 0.32), k), &m.recovery[3]);
    // Pro-spin rudder continues; rudder and aileron both with the spin is not covered.
    const RecoveryRule* pro = analysis::recovery_rule(m, pro_spin(k), k);
    ASSERT_NE(pro, nullptr);
    EXPECT_EQ(pro->effect, analysis::RecoveryEffect::continues);
    EXPECT_EQ(analysis::recovery_rule(m, controls(1.0, k, k), k), nullptr);
  }
}

// Constant recovering controls applied in one frame: the turns from there to the stop
// are the rule's drawn N (the fall is linear in each stage: (ω0 + ω_s)/2·T1 = N − n_f,
// ω_s·T_f/2 = n_f; a frame of rate at either end); the final stage,
// from the stage rate (40°/s) to the stop, lasts T_f (within a frame) and turns
// ω_s·T_f/720; |ω| never rises and φ_a ends at zero.
TEST(TrainerRecovery, TurnsToRecoverAreTheRulesDrawAndTheFinalStageLastsTf) {
  const TrainerContext ctx = context();
  const ModeParameters& m = erect();
  for (const double k : {1.0, -1.0}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      for (const auto& rc : erect_recoveries()) {
        TrainerState s = developed(ctx, seed, k);
        step_for(ctx, s, pro_spin(k), 2.0);
        const PilotControls c = controls(rc.longitudinal, k * rc.lateral, k * rc.rudder);
        const RecoveryRule& rule = m.recovery[rc.rule];
        const double n = rule.turns->at(s.draws.recovery_turns);
        analysis::step_trainer(ctx, s, c, dt);  // the frame the controls are applied in
        ASSERT_EQ(s.phase, TrainerPhase::recovery) << rule.name;
        EXPECT_EQ(s.recovery_stage, 1);
        EXPECT_EQ(s.last_rule, rc.rule);
        double turns = 0.0, stage2_turns = 0.0, rate = std::abs(s.turn_rate_deg_s);
        double t_prime = -1.0, stage_rate_at = 0.0;
        int frames = 0;
        while (s.phase == TrainerPhase::recovery && frames < 60 * 120) {
          const int stage_before = s.recovery_stage;
          analysis::step_trainer(ctx, s, c, dt);
          ++frames;
          turns += s.turn_rate_deg_s * dt / 360.0;
          if (t_prime >= 0.0) stage2_turns += s.turn_rate_deg_s * dt / 360.0;
          EXPECT_LE(std::abs(s.turn_rate_deg_s), rate + 1e-9) << "the turn rate never rises in a recovery";
          EXPECT_GE(s.turn_rate_deg_s * k, -1e-9) << "no reversal";
          rate = std::abs(s.turn_rate_deg_s);
          if (stage_before == 1 && s.recovery_stage == 2) {
            t_prime = s.t_s;
            stage_rate_at = s.mean_rate_deg_s;
            EXPECT_NEAR(s.t_prime_s, s.t_s, 1e-9);
            EXPECT_LE(stage_rate_at, m.stage_rate_deg_s);
          }
        }
        ASSERT_EQ(s.phase, TrainerPhase::normal) << "the turn stopped";
        // The stage crossing and the stop each land within a frame: two frames' turns.
        const double frame_turns = spin_rate_deg_s(m, s.draws) * dt / 360.0;
        EXPECT_NEAR(turns * k, n, 2.0 * frame_turns) << rule.name << " seed " << seed << " k " << k;
        ASSERT_GE(t_prime, 0.0);
        const double t_f = m.final_stage_s.at(s.draws.final_stage);
        EXPECT_NEAR(s.t_s - t_prime, t_f, dt + 1e-9) << "T_f, " << rule.name;
        EXPECT_NEAR(stage2_turns * k, stage_rate_at * t_f / 720.0, 0.01) << "Eq. 10's linear fall";
        EXPECT_EQ(s.phi_amp_deg, 0.0);
        EXPECT_NEAR(s.turn_rate_deg_s, 0.0, 1e-6);
      }
    }
  }
}

// Table A3 items 2–3: a diving spiral (no tanks) recovers in the rule's seconds, from
// the state the recovery begins in to the stop (within a frame).
TEST(TrainerRecovery, DivingSpiralRecoversInTheRulesSeconds) {
  const TrainerContext ctx = context(false, 0.0);
  const ModeParameters& m = spiral();
  for (const double k : {1.0, -1.0}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      for (const PilotControls& c : {controls(0.0, 0.0, 0.0), controls(0.0, 0.0, -k)}) {
        TrainerState s = developed(ctx, seed, k);
        ASSERT_EQ(s.mode, SpinModeKind::diving_spiral);
        step_for(ctx, s, pro_spin(k), 2.0);
        const RecoveryRule* rule = analysis::recovery_rule(m, c, k);
        ASSERT_NE(rule, nullptr);
        ASSERT_TRUE(rule->seconds.has_value());
        const double seconds = rule->seconds->at(s.draws.recovery_turns);
        analysis::step_trainer(ctx, s, c, dt);  // the frame the controls are applied in
        ASSERT_EQ(s.phase, TrainerPhase::recovery);
        const double recovery_from = s.t_s;
        for (int frames = 0; s.phase == TrainerPhase::recovery && frames < 60 * 60; ++frames) {
          analysis::step_trainer(ctx, s, c, dt);
        }
        ASSERT_EQ(s.phase, TrainerPhase::normal) << rule->name;
        EXPECT_NEAR(s.t_s - recovery_from, seconds, dt + 1e-9) << rule->name << " seed " << seed;
      }
    }
  }
}

// "Premature removal of recovery control will result in the aircraft reverting to
// spin": back to the developed phase at once, the turn rate continuous (Eq. 6's 2 s
// lag: a frame moves it (ω_dev − ω)·Δt/2 s) and back to ω_dev.
TEST(TrainerRecovery, PrematureRemovalRevertsToTheSpin) {
  const TrainerContext ctx = context();
  for (const double k : {1.0, -1.0}) {
    TrainerState s = developed(ctx, 5, k);
    step_for(ctx, s, optimum(k), 1.0);
    ASSERT_EQ(s.phase, TrainerPhase::recovery);
    const double omega_dev = spin_rate_deg_s(erect(), s.draws);
    const double before = std::abs(s.turn_rate_deg_s);
    ASSERT_GT(before, 5.0);
    ASSERT_LT(before, omega_dev - 1.0) << "the recovery has slowed the spin";
    analysis::step_trainer(ctx, s, pro_spin(k), dt);
    EXPECT_EQ(s.phase, TrainerPhase::developed);
    EXPECT_EQ(s.recovery_stage, 0);
    EXPECT_FALSE(s.uncovered_controls);
    EXPECT_NEAR(std::abs(s.turn_rate_deg_s) - before, (omega_dev - before) * dt / 2.0, 1e-9);
    step_for(ctx, s, pro_spin(k), 20.0);
    EXPECT_EQ(s.phase, TrainerPhase::developed);
    EXPECT_NEAR(s.turn_rate_deg_s, k * omega_dev, omega_dev * std::exp(-10.0) + 1e-9);
  }
}

// Under 5°/s the turn ends whatever the controls (the needle is centred: Table A2
// item 3's "lateral control to neutral after turn stops" is not premature).
TEST(TrainerRecovery, RemovalBelowFiveDegreesPerSecondStillStops) {
  const TrainerContext ctx = context();
  TrainerState s = developed(ctx, 6, 1.0);
  int frames = 0;
  while (std::abs(s.turn_rate_deg_s) >= 5.0 || s.phase != TrainerPhase::recovery) {
    analysis::step_trainer(ctx, s, optimum(1.0), dt);
    ASSERT_LT(++frames, 60 * 60);
  }
  while (s.phase == TrainerPhase::recovery) {
    analysis::step_trainer(ctx, s, pro_spin(1.0), dt);
    ASSERT_NE(s.phase, TrainerPhase::developed);
    ASSERT_LT(++frames, 60 * 120);
  }
  EXPECT_EQ(s.phase, TrainerPhase::normal);
}

// A combination the parameters do not cover (rudder and aileron both with the
// spin): the spin goes on unchanged and the state says so; covered again, it clears.
TEST(TrainerRecovery, UncoveredCombinationKeepsTheSpinAndSaysSo) {
  const TrainerContext ctx = context();
  for (const double k : {1.0, -1.0}) {
    TrainerState s = developed(ctx, 4, k);
    const double omega = spin_rate_deg_s(erect(), s.draws);
    for (int i = 0; i < 300; ++i) {
      analysis::step_trainer(ctx, s, controls(1.0, k, k), dt);
      ASSERT_EQ(s.phase, TrainerPhase::developed);
      EXPECT_TRUE(s.uncovered_controls);
      EXPECT_NEAR(s.turn_rate_deg_s, k * omega, 1e-9);
    }
    analysis::step_trainer(ctx, s, pro_spin(k), dt);
    EXPECT_FALSE(s.uncovered_controls);
    // Rudder and aileron neutral with the stick aft: Table A2 item 6 wants it neutral too.
    analysis::step_trainer(ctx, s, controls(1.0, 0.0, 0.0), dt);
    EXPECT_TRUE(s.uncovered_controls);
    EXPECT_EQ(s.phase, TrainerPhase::developed);
  }
}

// --- Departure, loading, trim (Table A1; Table A2 items 1 and 4; Table A3 item 5) ----

// Table A2 item 4: trim below entry.min_trim_deg gives a post-stall gyration and no
// spin; the gyration lasts the draw and hands back to normal flight.
TEST(TrainerDeparture, TrimBelowTheMinimumGivesAGyrationAndNoSpin) {
  const TrainerContext ctx = context();
  for (const double trim : {-1.0, ta4j().entry.min_trim_deg - 0.1}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      TrainerStart st;
      st.trim_deg = trim;
      TrainerState s = analysis::start_trainer(ctx, st, seed);
      double departed_at = -1.0, gyration_s = 0.0;
      bool gyrated = false;
      for (int i = 0; i < 60 * 60; ++i) {
        const TrainerPhase before = s.phase;
        analysis::step_trainer(ctx, s, pro_spin(1.0, trim), dt);
        ASSERT_TRUE(s.phase == TrainerPhase::normal || s.phase == TrainerPhase::gyration)
            << "trim " << trim << " seed " << seed << ": " << analysis::trainer_phase_name(s.phase);
        if (before == TrainerPhase::normal && s.phase == TrainerPhase::gyration && !gyrated) {
          departed_at = s.t_s;  // the first gyration state
          gyrated = true;
        }
        if (gyrated && departed_at >= 0.0 && before == TrainerPhase::gyration && s.phase == TrainerPhase::normal) {
          gyration_s = s.t_s - departed_at;
          departed_at = -1.0;
        }
      }
      EXPECT_TRUE(gyrated);
      EXPECT_NEAR(gyration_s, ta4j().entry.gyration_s.at(s.draws.gyration_s), dt + 1e-9);
    }
  }
  // At the minimum trim, a spin.
  const TrainerState s = depart(ctx, 1, 1.0, ta4j().entry.min_trim_deg);
  EXPECT_EQ(s.phase, TrainerPhase::entry);
}

// Table A1: no stores → diving spiral; two tanks with more than 2000 lb → erect spin;
// empty tanks → diving spiral; between 0 and 2000 lb either, erect with probability
// fuel/2000 (binomial: within 4σ over 400 flights).
TEST(TrainerDeparture, TableA1LoadingChoosesTheMode) {
  const auto mode_of = [](bool tanks, double fuel, std::uint64_t seed) {
    const TrainerContext ctx = context(tanks, fuel);
    return depart(ctx, seed, 1.0).mode;
  };
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    EXPECT_EQ(mode_of(false, 0.0, seed), SpinModeKind::diving_spiral);
    EXPECT_EQ(mode_of(true, 0.0, seed), SpinModeKind::diving_spiral);
    EXPECT_EQ(mode_of(true, 3000.0, seed), SpinModeKind::erect_spin);
    EXPECT_EQ(mode_of(true, 2001.0, seed), SpinModeKind::erect_spin);
  }
  const double classic = ta4j().loading.classic_min_external_fuel_lb;
  const int n = 400;
  for (const double fuel : {500.0, 1000.0, 1500.0}) {
    int erect_count = 0;
    for (int i = 1; i <= n; ++i) {
      erect_count += mode_of(true, fuel, static_cast<std::uint64_t>(i)) == SpinModeKind::erect_spin ? 1 : 0;
    }
    const double p = fuel / classic;
    const double sigma = std::sqrt(p * (1.0 - p) / n);
    EXPECT_NEAR(static_cast<double>(erect_count) / n, p, 4.0 * sigma) << fuel << " lb";
  }
}

// Table A3 item 5: lateral stick alone at the departure AOA gives a diving spiral in
// the aileron's direction, whatever the loading.
TEST(TrainerDeparture, AileronAloneEntersADivingSpiral) {
  const TrainerContext ctx = context();
  for (const double k : {1.0, -1.0}) {
    const TrainerState s = depart(ctx, 1, k, a2_trim_deg, controls(1.0, k, 0.0));
    EXPECT_EQ(s.phase, TrainerPhase::entry);
    EXPECT_EQ(s.mode, SpinModeKind::diving_spiral);
    EXPECT_EQ(s.ksign, k);
  }
}

// The departure happens on the AOA indicator, at entry.aoa_units (the frame it is
// first reached: within a frame's AOA change of it).
TEST(TrainerDeparture, DepartsWhenTheAoaIndicatorReachesTheEntryUnits) {
  const TrainerContext ctx = context();
  TrainerStart st;
  st.trim_deg = a2_trim_deg;
  TrainerState s = analysis::start_trainer(ctx, st, 1);
  TrainerState prev = s;
  while (s.phase == TrainerPhase::normal) {
    prev = s;
    analysis::step_trainer(ctx, s, pro_spin(1.0), dt);
    ASSERT_LT(s.t_s, 60.0);
  }
  const auto& k = ta4j().instruments;
  EXPECT_LT(analysis::aoa_units(k, prev.alpha_deg), ta4j().entry.aoa_units);
  EXPECT_GE(analysis::aoa_units(k, s.alpha_deg), ta4j().entry.aoa_units);
}

// --- Determinism and symmetry ---------------------------------------------------------

// Table A2's classic right spin and optimum recovery for side k, as fly_trainer flies it.
analysis::TrainerFlightInputs spin_flight(std::uint64_t seed, double k) {
  using analysis::ScriptStep;
  using analysis::TriggerKind;
  std::vector<ScriptStep> steps(5);
  steps[0].trigger = TriggerKind::time;
  steps[0].longitudinal = analysis::LongitudinalMode::hold_level;
  steps[1].trigger = TriggerKind::aoa_units;
  steps[1].value = 20.5;
  steps[1].rudder = k;
  steps[1].ramp_s = 0.5;
  steps[2].trigger = TriggerKind::after;
  steps[2].value = 0.5;
  steps[2].stick_longitudinal = 1.0;
  steps[2].ramp_s = 2.0;
  steps[3].trigger = TriggerKind::turns;
  steps[3].value = 5.0;
  steps[3].rudder = -k;
  steps[3].stick_lateral = k;
  steps[3].stick_longitudinal = 0.0;
  steps[3].ramp_s = 0.5;
  steps[3].recovery = true;
  steps[4].trigger = TriggerKind::stopped;
  steps[4].rudder = 0.0;
  steps[4].stick_lateral = 0.0;
  steps[4].longitudinal = analysis::LongitudinalMode::pull_out;
  steps[4].pull_out_g = 2.0;
  analysis::TrainerFlightInputs in;
  in.context = context();
  in.start.trim_deg = a2_trim_deg;
  in.seed = seed;
  in.script = steps;
  in.duration_s = 90.0;
  in.stop_after_recovery_s = 10.0;
  return in;
}

std::vector<double> row_values(const analysis::TrainerRow& r) {
  const auto& h = r.row;
  return {h.t_s,      h.north_m,     h.east_m,      h.altitude_m, h.velocity_m_s, h.alpha_deg,
          h.beta_deg, h.phi_deg,     h.theta_deg,   h.psi_deg,    h.p_rad_s,      h.q_rad_s,
          h.r_rad_s,  h.omega_rad_s, h.load_factor, r.aoa_units,  r.ias_kt,       r.turn_needle};
}

TEST(TrainerDeterminism, SameSeedAndScriptGiveBitIdenticalRows) {
  const auto a = analysis::fly_trainer(spin_flight(7, 1.0));
  const auto b = analysis::fly_trainer(spin_flight(7, 1.0));
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 100U);
  ASSERT_TRUE(a.recovery_at_s.has_value()) << "the flight spun and recovered";
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const auto va = row_values(a.rows[i]), vb = row_values(b.rows[i]);
    for (std::size_t j = 0; j < va.size(); ++j) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(va[j]), std::bit_cast<std::uint64_t>(vb[j]))
          << "row " << i << " col " << j;
    }
    ASSERT_EQ(a.rows[i].phase, b.rows[i].phase);
  }
  EXPECT_EQ(a.events.size(), b.events.size());
}

TEST(TrainerDeterminism, DifferentSeedsGiveDifferentFlights) {
  const auto a = analysis::fly_trainer(spin_flight(7, 1.0));
  const auto b = analysis::fly_trainer(spin_flight(8, 1.0));
  bool differ = a.rows.size() != b.rows.size();
  for (std::size_t i = 0; !differ && i < a.rows.size(); ++i) differ = row_values(a.rows[i]) != row_values(b.rows[i]);
  EXPECT_TRUE(differ);
  // Not only somewhere: the developed spin's period is each flight's own draw.
  const auto sa = analysis::start_trainer(context(), {}, 7), sb = analysis::start_trainer(context(), {}, 8);
  EXPECT_NE(sa.draws.seconds_per_turn, sb.draws.seconds_per_turn);
}

// Table A2's note: the left spin is symmetric to the right. Same seed, mirrored
// controls: φ, ψ, p, r, the turn rate and the needle opposite; θ, α, q, airspeed,
// altitude and the phase equal.
TEST(TrainerDeterminism, LeftAndRightSpinsAreMirrorImages) {
  for (std::uint64_t seed : {3U, 11U}) {
    const auto right = analysis::fly_trainer(spin_flight(seed, 1.0));
    const auto left = analysis::fly_trainer(spin_flight(seed, -1.0));
    ASSERT_EQ(right.rows.size(), left.rows.size());
    EXPECT_EQ(right.ksign, 1.0);
    EXPECT_EQ(left.ksign, -1.0);
    const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(a)); };
    for (std::size_t i = 0; i < right.rows.size(); ++i) {
      const auto& r = right.rows[i];
      const auto& l = left.rows[i];
      ASSERT_EQ(r.phase, l.phase) << "row " << i;
      ASSERT_TRUE(near(r.row.phi_deg, -l.row.phi_deg))
          << "φ row " << i << ": " << r.row.phi_deg << " " << l.row.phi_deg;
      ASSERT_TRUE(near(std::abs(wrap_deg(r.row.psi_deg + l.row.psi_deg)), 0.0)) << "ψ row " << i;
      ASSERT_TRUE(near(r.row.r_rad_s, -l.row.r_rad_s)) << "r row " << i;
      ASSERT_TRUE(near(r.row.p_rad_s, -l.row.p_rad_s)) << "p row " << i;
      ASSERT_TRUE(near(r.row.omega_rad_s, -l.row.omega_rad_s)) << "turn rate row " << i;
      ASSERT_TRUE(near(r.turn_needle, -l.turn_needle)) << "needle row " << i;
      ASSERT_TRUE(near(r.row.theta_deg, l.row.theta_deg)) << "θ row " << i;
      ASSERT_TRUE(near(r.row.alpha_deg, l.row.alpha_deg)) << "α row " << i;
      ASSERT_TRUE(near(r.row.q_rad_s, l.row.q_rad_s)) << "q row " << i;
      ASSERT_TRUE(near(r.ias_kt, l.ias_kt)) << "IAS row " << i;
      ASSERT_TRUE(near(r.row.altitude_m, l.row.altitude_m)) << "altitude row " << i;
      ASSERT_TRUE(near(r.row.east_m, -l.row.east_m)) << "east row " << i;
    }
  }
}

// --- The state and the frame -----------------------------------------------------------

TEST(TrainerState, FitsInOneKibibyte) {
  ::testing::Test::RecordProperty("sizeof_TrainerState", static_cast<int>(sizeof(TrainerState)));
  EXPECT_LE(sizeof(TrainerState), 1024U);
  // A plain value: a session is frozen or reset by keeping a copy.
  EXPECT_TRUE(std::is_trivially_copyable_v<TrainerState>);
}

TEST(TrainerState, CopyResetsTheFlight) {
  const TrainerContext ctx = context();
  TrainerState s = developed(ctx, 2, 1.0);
  const TrainerState saved = s;
  step_for(ctx, s, pro_spin(1.0), 3.0);
  TrainerState again = saved;
  step_for(ctx, again, pro_spin(1.0), 3.0);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(s.phi_deg), std::bit_cast<std::uint64_t>(again.phi_deg));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(s.psi_deg), std::bit_cast<std::uint64_t>(again.psi_deg));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(s.altitude_m), std::bit_cast<std::uint64_t>(again.altitude_m));
}

TEST(TrainerState, FrameTimeAndStartAreChecked) {
  const TrainerContext ctx = context();
  TrainerState s = analysis::start_trainer(ctx, {}, 1);
  EXPECT_THROW(analysis::step_trainer(ctx, s, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(analysis::step_trainer(ctx, s, {}, 0.11), std::invalid_argument);
  EXPECT_THROW(analysis::step_trainer(ctx, s, {}, std::nan("")), std::invalid_argument);
  TrainerStart slow;
  slow.ias_kt = 80.0;  // below the jet model's stall speed
  EXPECT_THROW((void)analysis::start_trainer(ctx, slow, 1), std::invalid_argument);
}

// The start is Table A1's 1 g wings-level flight: the displayed state is the jet
// model's trim, at the start's IAS.
TEST(TrainerState, StartIsLevelFlightAtTheStartsAirspeed) {
  const TrainerContext ctx = context();
  TrainerStart st;
  st.trim_deg = a2_trim_deg;
  const TrainerState s = analysis::start_trainer(ctx, st, 1);
  EXPECT_EQ(s.phase, TrainerPhase::normal);
  EXPECT_NEAR(s.ias_kt, st.ias_kt, 1e-9);
  EXPECT_NEAR(s.altitude_m, st.altitude_ft * analysis::m_per_ft, 1e-9);
  EXPECT_EQ(s.phi_deg, 0.0);
  EXPECT_NEAR(s.theta_deg, s.alpha_deg, 1e-12) << "level: θ = α";
  // The stick that flies the trim with this trim setting: δe(stick, trim) = δe_trim.
  PilotControls c = controls(s.trim_stick, 0.0, 0.0);
  double alpha = 0.0, de = 0.0;
  // Table A1's loading: the basic aircraft, two tanks and 3000 lb of fuel in them.
  const double mass_kg = ta4j().mass_case.mass_kg + (2.0 * ta4j().tank_empty_mass_lb + 3000.0) * 0.45359237;
  const analysis::JetFlightInputs in{&ta4j().jet, ta4j().reference, mass_kg, ta4j().mass_case.iyy_kg_m2};
  ASSERT_TRUE(analysis::trim_jet_level(in, s.tas_m_s, s.altitude_m, alpha, de));
  EXPECT_NEAR(analysis::surfaces_of(c, ta4j().gearing).de_deg, de, 1e-9);
  EXPECT_NEAR(s.alpha_deg, alpha, 1e-9);
}

}  // namespace rotary::trainer_model_tests

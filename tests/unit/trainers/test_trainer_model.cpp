// The spin trainer's phase equations (seed 001 "Simulation Method", Eqs. 1–10; issue
// 16) stepped frame by frame with step_trainer on the TA-4J parameters
// (data/trainers/ta4j.json). Every tolerance comes from the equations: a frame's
// worth of the quantity (its rate × Δt), the discrete form of an exponential lag,
// or floating-point round-off where the model computes the value in closed form.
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

// --- Entry and incipient spin (Eqs. 1–4) -------------------------------------------

// Eqs. 1–2: during the roll φ advances φ̇Δt a frame, φ̇ = (360·ksign − φ0)/(t* − t0),
// t* − t0 the flight's draw of roll_s, ksign the rudder's side.
TEST(TrainerEntry, RollAdvancesAtTheRateOfEquationTwo) {
  const TrainerContext ctx = context();
  for (const double k : {1.0, -1.0}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      TrainerState s = depart(ctx, seed, k);
      ASSERT_EQ(s.phase, TrainerPhase::entry);
      EXPECT_EQ(s.ksign, k) << "ksign = sign of the rudder at t0";
      EXPECT_EQ(s.mode, SpinModeKind::erect_spin);
      const double roll_s = s.t_star_s - s.t0_s;
      EXPECT_NEAR(roll_s, erect().roll_s.at(s.draws.roll_s), 1e-9);
      const double rate = (360.0 * k - s.phi0_deg) / roll_s;
      double before = s.roll_angle_deg;
      int frames = 0;
      // Frames wholly inside the roll (the one that ends past t* switches to Eq. 3).
      while (s.t_s + dt < s.t_star_s - 1e-9) {
        analysis::step_trainer(ctx, s, pro_spin(k), dt);
        ASSERT_EQ(s.phase, TrainerPhase::entry);
        EXPECT_NEAR(s.roll_angle_deg - before, rate * dt, 1e-9) << "seed " << seed << " t " << s.t_s;
        EXPECT_NEAR(wrap_deg(s.phi_deg - s.roll_angle_deg), 0.0, 1e-9) << "φ is the roll angle, wrapped";
        EXPECT_GE(s.roll_angle_deg * k, before * k) << "the roll goes the rudder's way all the time";
        before = s.roll_angle_deg;
        ++frames;
      }
      EXPECT_GE(frames, static_cast<int>(roll_s / dt) - 2);
    }
  }
}

// Eq. 1 integrated: φ(t) = φ0 + φ̇·(t − t0), so the roll is complete — the unwrapped
// roll angle 360·ksign — at t* (within the frame that straddles t*: |φ̇|·Δt).
// (t0 is the end of the frame that departs: stamped at its start, the roll ended a
// frame short of 360°.)
TEST(TrainerEntry, RollIsCompleteAtTStar) {
  const TrainerContext ctx = context();
  for (const double k : {1.0, -1.0}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      TrainerState s = depart(ctx, seed, k);
      const double rate = (360.0 * k - s.phi0_deg) / (s.t_star_s - s.t0_s);
      double worst = 0.0;  // |φ(t) − (φ0 + φ̇(t − t0))| over the roll's frames
      TrainerState last = s;
      while (s.t_s <= s.t_star_s) {
        worst = std::max(worst, std::abs(s.roll_angle_deg - (s.phi0_deg + rate * (s.t_s - s.t0_s))));
        last = s;
        analysis::step_trainer(ctx, s, pro_spin(k), dt);
      }
      EXPECT_LE(worst, 1e-6) << "seed " << seed << " k " << k << ": Eq. 1 integrated, φ̇Δt = " << rate * dt;
      // `last` is the last state at or before t*: its roll is within a frame of done.
      EXPECT_LE(std::abs(last.roll_angle_deg - 360.0 * k), std::abs(rate) * dt + 1e-9)
          << "seed " << seed << " k " << k << " roll at " << last.t_s << " (t* " << last.t_star_s
          << "): " << last.roll_angle_deg;
    }
  }
}

// Eqs. 3–4 after t*: φ = φ_a·sin(2π(t − t*)/T_φ)·ksign, φ_a → φ_ac exponentially with
// time constant T_φ: one T_φ after t* it has gone 1 − 1/e of the way (the discrete
// lag (1 − Δt/T)^n and the frame nearest T_φ: within Δt/T_φ).
TEST(TrainerEntry, IncipientAmplitudeApproachesItsTargetWithTimeConstantTPhi) {
  const TrainerContext ctx = context();
  for (const double k : {1.0, -1.0}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      TrainerState s = depart(ctx, seed, k);
      TrainerState prev = s;
      while (s.t_s <= s.t_star_s) {
        prev = s;
        analysis::step_trainer(ctx, s, pro_spin(k), dt);
      }
      // φ_a initialised at t* to the roll angle there.
      const double a0 = prev.phi_amp_deg;
      EXPECT_NEAR(a0, std::abs(prev.phi_deg), 1e-12);
      const double t_phi = erect().phi_period_s.at(s.draws.phi_period);
      const double target = erect().incipient_phi_amplitude_deg.at(s.draws.incipient_amp);
      // The incipient target holds for 30 % of (t_dev − t*), longer than T_φ here.
      ASSERT_GT(0.3 * (s.t_dev_s - s.t_star_s), t_phi);
      const auto n = static_cast<int>(std::lround(t_phi / dt));
      for (int i = 1;; ++i) {
        ASSERT_EQ(s.phase, TrainerPhase::entry);
        const double expect_phi = s.phi_amp_deg * std::sin(analysis::two_pi * (s.t_s - s.t_star_s) / t_phi) * k;
        EXPECT_NEAR(s.phi_deg, expect_phi, 1e-9) << "Eq. 3, seed " << seed << " frame " << i;
        if (i == n) break;
        analysis::step_trainer(ctx, s, pro_spin(k), dt);
      }
      const double fraction = (s.phi_amp_deg - a0) / (target - a0);
      EXPECT_NEAR(fraction, 1.0 - std::exp(-1.0), dt / t_phi) << "seed " << seed;
    }
  }
}

// The entry ends in the developed spin at t_dev = t0 + entry_s (the draw), having
// turned the drawn entry_turns; the turn rate then is the developed one.
TEST(TrainerEntry, EntryTurnsAndLengthAreTheDraws) {
  const TrainerContext ctx = context();
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    TrainerState s = depart(ctx, seed, 1.0);
    const double t0 = s.t0_s;
    double turns = s.turn_rate_deg_s * dt / 360.0;
    while (s.phase == TrainerPhase::entry) {
      analysis::step_trainer(ctx, s, pro_spin(1.0), dt);
      turns += s.turn_rate_deg_s * dt / 360.0;
    }
    ASSERT_EQ(s.phase, TrainerPhase::developed);
    const double entry_s = erect().entry_s.at(s.draws.entry_s);
    EXPECT_NEAR(s.t_s - t0, entry_s, dt + 1e-9);
    // A frame of the developed rate either end.
    const double frame_turns = spin_rate_deg_s(erect(), s.draws) * dt / 360.0;
    EXPECT_NEAR(turns, erect().entry_turns.at(s.draws.entry_turns), 2.0 * frame_turns) << "seed " << seed;
    EXPECT_NEAR(s.turn_rate_deg_s, spin_rate_deg_s(erect(), s.draws), 1e-9);
  }
}

// --- Developed spin (Eqs. 5–6) -------------------------------------------------------

// Table A2 item 2 with pro-spin controls: the turn rate is ksign·360/(s per turn) of
// the draw; the rate about the vertical from the state's body rates is the same (the
// heading absorbs φ̇ sin θ); the height lost per turn is the draw's.
TEST(TrainerDeveloped, TurnRateIsTheDrawnSecondsPerTurn) {
  const TrainerContext ctx = context();
  for (const double k : {1.0, -1.0}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      TrainerState s = developed(ctx, seed, k);
      const double omega = spin_rate_deg_s(erect(), s.draws);
      const double h_turn_m = erect().height_loss_per_turn_ft.at(s.draws.height_per_turn) * analysis::m_per_ft;
      const double alt0 = s.altitude_m;
      const int frames = 600;
      for (int i = 0; i < frames; ++i) {
        analysis::step_trainer(ctx, s, pro_spin(k), dt);
        ASSERT_EQ(s.phase, TrainerPhase::developed);
        EXPECT_NEAR(s.turn_rate_deg_s, k * omega, 1e-9);
        const double vertical =
            analysis::vertical_turn_rate_rad_s(s.phi_deg * analysis::rad_per_deg, s.theta_deg * analysis::rad_per_deg,
                                               s.p_rad_s, s.q_rad_s, s.r_rad_s) *
            analysis::deg_per_rad;
        EXPECT_NEAR(vertical, s.turn_rate_deg_s, 1e-6) << "seed " << seed << " frame " << i;
        EXPECT_FALSE(s.uncovered_controls);
      }
      const double turns = omega * frames * dt / 360.0;
      EXPECT_NEAR(alt0 - s.altitude_m, h_turn_m * turns, 1e-6);
      // The cockpit: AOA pegged at 30 units, the turn needle pegged in the spin's direction.
      EXPECT_EQ(analysis::aoa_units(ta4j().instruments, s.alpha_deg), ta4j().instruments.aoa_units_max);
      EXPECT_EQ(analysis::turn_needle(ta4j().instruments, s.turn_rate_deg_s), k);
    }
  }
}

// θ = θ̄ + θ_a sin(…), α and IAS likewise: once the lags have settled (many time
// constants), each stays within its drawn mean ± drawn amplitude.
TEST(TrainerDeveloped, AttitudeOscillatesAboutTheDrawnMeans) {
  const TrainerContext ctx = context();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    TrainerState s = developed(ctx, seed, 1.0);
    step_for(ctx, s, pro_spin(1.0), 40.0);  // 20 of the means' 2 s lag, ≥ 8 of the airspeed's
    const FlightDraws& d = s.draws;
    const ModeParameters& m = erect();
    const double th = m.theta_deg.mean.at(d.theta_mean), tha = m.theta_deg.amplitude.at(d.theta_amp);
    const double al = m.alpha_deg.mean.at(d.alpha_mean), ala = m.alpha_deg.amplitude.at(d.alpha_amp);
    const double v = m.ias_kt.mean.at(d.ias_mean), va = m.ias_kt.amplitude.at(d.ias_amp);
    double th_min = 1e9, th_max = -1e9;
    for (int i = 0; i < 600; ++i) {
      analysis::step_trainer(ctx, s, pro_spin(1.0), dt);
      EXPECT_LE(std::abs(s.theta_deg - th), tha + 1e-3);
      EXPECT_LE(std::abs(s.alpha_deg - al), ala + 1e-3);
      EXPECT_LE(std::abs(s.ias_kt - v), va + 0.05);  // e^-8 of the airspeed's entry lag
      th_min = std::min(th_min, s.theta_deg);
      th_max = std::max(th_max, s.theta_deg);
    }
    // Ten seconds hold several periods: the swing reaches the amplitude within a frame's move.
    const double t_theta = m.theta_deg.period_s.at(d.theta_period);
    const double frame_move = analysis::two_pi * tha * dt / t_theta;
    EXPECT_NEAR(th_max - th_min, 2.0 * tha, 2.0 * frame_move + 1e-3);
  }
}

// Eq. 6: φ'_ac = 3|δa| above δa_max/3, the draw (Eq. 6's "20") below; capped at
// phi_amplitude_max_deg; the lag has time constant T_φ (12 T_φ: within e^-12 of it).
TEST(TrainerDeveloped, RollAmplitudeFollowsEquationSix) {
  const TrainerContext ctx = context();
  const double da_max = ta4j().gearing.aileron_max_deg;
  struct Case {
    double lateral;  // against the spin (Table A2 item 2's left stick in a right spin)
    bool above_third;
  };
  for (const Case c : {Case{-0.5, true}, Case{-0.3, false}, Case{-1.0, true}}) {
    TrainerState s = developed(ctx, 3, 1.0);
    const double t_phi = erect().phi_period_s.at(s.draws.phi_period);
    const PilotControls in = controls(1.0, c.lateral, 1.0);
    step_for(ctx, s, in, 12.0 * t_phi);
    const double da = std::abs(c.lateral) * da_max;
    ASSERT_EQ(da > da_max / 3.0, c.above_third);
    const double target =
        std::min(c.above_third ? erect().phi_amplitude_per_aileron * da : erect().phi_amplitude_deg.at(s.draws.phi_amp),
                 erect().phi_amplitude_max_deg);
    EXPECT_NEAR(s.phi_amp_deg, target, 60.0 * std::exp(-12.0) + 1e-3) << "lateral " << c.lateral;
    EXPECT_EQ(s.phase, TrainerPhase::developed);
    EXPECT_FALSE(s.uncovered_controls) << "pro-spin rudder with the aileron against or neutral is covered";
  }
}

// Table A3 item 1: the diving spiral's roll amplitude grows with airspeed, φ_ac =
// φ'_ac + per_kt·(IAS̄ − IAS̄_lo), followed with Eq. 4's lag T_φ; once the mean
// airspeed has settled (5 of its time constants) the amplitude is the target within
// the lag of what is left of the airspeed's change.
TEST(TrainerDeveloped, DivingSpiralRollAmplitudeGrowsWithAirspeed) {
  const TrainerContext ctx = context(false);
  int tested = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    TrainerState s = developed(ctx, seed, 1.0);
    ASSERT_EQ(s.mode, analysis::SpinModeKind::diving_spiral);
    const FlightDraws& d = s.draws;
    const double ias_target = spiral().ias_kt.mean.at(d.ias_mean);
    if (ias_target - spiral().ias_kt.mean.lo < 4.0) continue;  // too little growth to see
    step_for(ctx, s, pro_spin(1.0), 5.0 * spiral().ias_time_constant_s.at(d.ias_tau));
    ASSERT_EQ(s.phase, TrainerPhase::developed);
    const double base = spiral().phi_amplitude_deg.at(d.phi_amp);
    const double growth = spiral().phi_amplitude_per_kt * (s.ias_mean_kt - spiral().ias_kt.mean.lo);
    const double target = std::min(base + growth, spiral().phi_amplitude_max_deg);
    EXPECT_GT(growth, 3.0) << "seed " << seed;  // the airspeed grew enough to see it
    EXPECT_NEAR(s.phi_amp_deg, target, 0.5) << "seed " << seed;
    EXPECT_GT(s.phi_amp_deg, base + 3.0) << "seed " << seed;
    ++tested;
  }
  EXPECT_GE(tested, 3);
}

// Eq. 6's φ''_ac and Table A2 item 9: forward stick (δe above a₁) adds Δφ to the
// roll amplitude and forward_turn_rate_increase to the turn rate (2 s lag).
TEST(TrainerDeveloped, ForwardElevatorSpeedsTheSpinUp) {
  const TrainerContext ctx = context();
  TrainerState s = developed(ctx, 2, 1.0);
  const PilotControls forward = controls(-0.5, 0.0, 1.0);
  ASSERT_GT(analysis::surfaces_of(forward, ta4j().gearing).de_deg, erect().forward_elevator_deg);
  step_for(ctx, s, forward, 30.0);
  const double omega = spin_rate_deg_s(erect(), s.draws);
  EXPECT_NEAR(s.turn_rate_deg_s, omega + erect().forward_turn_rate_increase_deg_s, 20.0 * std::exp(-15.0) + 1e-6);
  EXPECT_NEAR(s.phi_amp_deg, erect().phi_amplitude_deg.at(s.draws.phi_amp) + erect().forward_phi_increase_deg, 1e-3);
}

}  // namespace rotary::trainer_model_tests

namespace rotary::trainer_model_tests {

// --- A host's own normal flight (step_trainer_hosted) --------------------------------

// A host flying normal flight on its own model: the trainer takes the host's state in
// normal flight and departs on it (AOA units with the rudder), then the phase
// equations drive the state whatever the host says, until the turn has stopped.
TEST(TrainerHosted, TheHostFliesNormalFlightAndTheTrainerTheSpin) {
  const TrainerContext ctx = context();
  TrainerState s = analysis::start_trainer(ctx, TrainerStart{150.0, 30000.0, 0.0, a2_trim_deg}, 5);
  analysis::HostFlightState host;
  host.altitude_m = 9000.0;
  host.tas_m_s = 120.0;
  host.theta_deg = 5.0;
  const double units_per_deg = ta4j().instruments.aoa_units_per_deg;
  const double entry_alpha = (ta4j().entry.aoa_units - ta4j().instruments.aoa_units_offset) / units_per_deg;
  int frames = 0;
  for (; s.phase == TrainerPhase::normal && frames < 60 * 30; ++frames) {
    host.alpha_deg = 10.0 + frames * dt;  // the host's α rises 1°/s
    host.north_m += host.tas_m_s * dt;
    analysis::step_trainer_hosted(ctx, s, pro_spin(1.0), host, dt);
    if (s.phase == TrainerPhase::normal) {
      EXPECT_EQ(s.alpha_deg, host.alpha_deg);  // in normal flight the host's state is the trainer's
      EXPECT_EQ(s.north_m, host.north_m);
    }
  }
  ASSERT_EQ(s.phase, TrainerPhase::entry);
  // It departed in the frame the host's α reached the entry AOA (within that frame's α step).
  EXPECT_NEAR(host.alpha_deg, entry_alpha, 1.0 * dt + 1e-9);
  EXPECT_NEAR(s.t0_s, s.t_s, 1e-12) << "t0 is the end of the departing frame";
  // Past the departure the host's numbers change nothing.
  TrainerState a = s, b = s;
  analysis::HostFlightState wild = host;
  wild.alpha_deg = -40.0;
  wild.altitude_m = 100.0;
  for (int i = 0; i < 600; ++i) {
    analysis::step_trainer_hosted(ctx, a, pro_spin(1.0), host, dt);
    analysis::step_trainer_hosted(ctx, b, pro_spin(1.0), wild, dt);
  }
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.alpha_deg, b.alpha_deg);
  EXPECT_EQ(a.altitude_m, b.altitude_m);
  EXPECT_EQ(a.psi_deg, b.psi_deg);
  // Recovered, the host takes over again from the displayed state.
  step_for(ctx, a, pro_spin(1.0), 20.0);
  for (int i = 0; i < 60 * 30 && a.phase != TrainerPhase::normal; ++i) {
    analysis::step_trainer_hosted(ctx, a, optimum(1.0), host, dt);
  }
  ASSERT_EQ(a.phase, TrainerPhase::normal);
  host.alpha_deg = 3.0;
  analysis::step_trainer_hosted(ctx, a, controls(0.0, 0.0, 0.0), host, dt);
  EXPECT_EQ(a.alpha_deg, 3.0);
}

}  // namespace rotary::trainer_model_tests

#pragma once
// Internal to analysis/trainer: the phase equations (spin_phases.cpp) and the
// helpers trainer_model.cpp and they share.
#include <cstdint>

#include "analysis/trainer/trainer_model.hpp"

namespace rotary::analysis::trainer_detail {

// xoshiro256** (Blackman & Vigna), seeded by SplitMix64: small, fast, and the same
// sequence on every platform (std::mt19937's distributions are not specified to be).
void seed_rng(TrainerState& s, std::uint64_t seed);
double uniform01(TrainerState& s);

// sin(2π(t − t_ref)/T): the oscillations of Eqs. 3, 5, 8 and 9.
double sine(double t, double t_ref, double period_s);
double smoothstep(double x);  // 0 below 0, 1 above 1, 3x² − 2x³ between
double wrap_deg(double a);    // to (−180, 180]

// The phases of the spin, one frame each (the equations are in spin_phases.cpp).
// The begin_ functions are called at the end of a frame: `now_s` is its end time.
void begin_entry(const TrainerContext& ctx, TrainerState& s, SpinModeKind mode, double ksign, double now_s);
void step_entry(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt);
void step_developed(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt);
void begin_recovery(const TrainerContext& ctx, TrainerState& s, const RecoveryRule& rule, double now_s);
void step_recovery(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt);
void begin_gyration(const TrainerContext& ctx, TrainerState& s, double ksign, double now_s);
void step_gyration(const TrainerContext& ctx, TrainerState& s, double dt);

// Normal flight on the aerodynamic model, and the hand-overs to and from it.
void step_normal(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, double dt);
void resume_normal_flight(const TrainerContext& ctx, TrainerState& s);

// Descent, position and heading of a frame in which the spin equations set φ, θ, α
// and the turn rate (ψ̇ = ω + φ̇ sin θ, so that the rate about the vertical is ω).
void advance_displayed(TrainerState& s, double dphi_deg, double descent_m_s, double dt);

const ModeParameters& mode_of(const TrainerContext& ctx, const TrainerState& s);

}  // namespace rotary::analysis::trainer_detail

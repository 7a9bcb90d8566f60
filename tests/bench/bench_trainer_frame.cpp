// One computer frame of the spin trainer (issue 16; seed 001 "Simulation Method": the
// OFT ran the spin in 1550 words, a frame must cost next to nothing): step_trainer at
// 60 Hz on the TA-4J parameters (data/trainers/ta4j.json) in each phase — normal
// flight on the jet model, the entry, the developed spin, the recovery. Goal: ≤ 1 µs
// a frame. The state is reset from a copy every `reset` frames so that the phase
// stays the one measured (checked before timing). And one whole Table A2 acceptance
// (data/cards/ta4j-table-a2.json, 20 seeds, run_acceptance).
#include <benchmark/benchmark.h>

#include <boost/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/trainer/trainer_acceptance.hpp"
#include "analysis/trainer/trainer_model.hpp"
#include "server/trainers/trainer_card_json.hpp"
#include "server/trainers/trainer_json.hpp"
#include "tests/unit/trainers/trainer_test_data.hpp"

namespace rotary::bench_trainer_frame {

using analysis::PilotControls;
using analysis::TrainerContext;
using analysis::TrainerPhase;
using analysis::TrainerState;

constexpr double dt = 1.0 / 60.0;
constexpr double trim_deg = 4.0;

using trainer_test::load_json;

const analysis::TrainerParameters& ta4j() {
  static const trainers::TrainerDocument doc = trainers::read_trainer(load_json("data/trainers/ta4j.json"));
  return doc.parameters;
}

// Table A2's loading: two tanks, 3000 lb (the classic erect spin).
TrainerContext context() {
  TrainerContext c;
  c.parameters = &ta4j();
  c.loading.tanks = true;
  c.loading.external_fuel_lb = 3000.0;
  return c;
}

PilotControls controls(double longitudinal, double lateral, double rudder) {
  PilotControls c;
  c.stick_longitudinal = longitudinal;
  c.stick_lateral = lateral;
  c.rudder = rudder;
  c.trim_deg = trim_deg;
  return c;
}

const PilotControls pro_spin = controls(1.0, 0.0, 1.0);  // right spin: rudder with, stick aft
const PilotControls optimum = controls(0.0, 1.0, -1.0);  // Table A2 item 3

// A state in a phase, the controls that keep it there, and how many frames it stays.
struct Prepared {
  TrainerState state;
  PilotControls controls;
  TrainerPhase phase = TrainerPhase::normal;
  int reset = 240;
};

void run_until(const TrainerContext& ctx, TrainerState& s, const PilotControls& c, TrainerPhase leave) {
  for (int i = 0; i < 60 * 120 && s.phase == leave; ++i) analysis::step_trainer(ctx, s, c, dt);
}

Prepared normal_flight(const TrainerContext& ctx) {
  analysis::TrainerStart st;
  st.trim_deg = trim_deg;
  const TrainerState s = analysis::start_trainer(ctx, st, 1);
  return {s, controls(s.trim_stick, 0.0, 0.0), TrainerPhase::normal, 240};
}

Prepared entry(const TrainerContext& ctx) {
  TrainerState s = normal_flight(ctx).state;
  run_until(ctx, s, pro_spin, TrainerPhase::normal);
  // 10 s from the departure: the roll (Eqs. 1–2) and the incipient spin (Eqs. 3–4).
  return {s, pro_spin, TrainerPhase::entry, 600};
}

Prepared developed(const TrainerContext& ctx) {
  TrainerState s = entry(ctx).state;
  run_until(ctx, s, pro_spin, TrainerPhase::entry);
  return {s, pro_spin, TrainerPhase::developed, 240};
}

Prepared recovery(const TrainerContext& ctx) {
  TrainerState s = developed(ctx).state;
  analysis::step_trainer(ctx, s, optimum, dt);
  // 2 s of stage 1 (Eq. 7): the optimum recovery takes 1–1.4 turns, over 4 s.
  return {s, optimum, TrainerPhase::recovery, 120};
}

// The phase must hold over `reset` frames, or the figure would be another phase's.
bool holds(const TrainerContext& ctx, const Prepared& p) {
  if (p.state.phase != p.phase) return false;
  TrainerState s = p.state;
  for (int i = 0; i < p.reset; ++i) {
    analysis::step_trainer(ctx, s, p.controls, dt);
    if (s.phase != p.phase) return false;
  }
  return true;
}

void frames(benchmark::State& state, Prepared (*prepare)(const TrainerContext&)) {
  const TrainerContext ctx = context();
  const Prepared p = prepare(ctx);
  if (!holds(ctx, p)) {
    state.SkipWithError("the prepared state leaves its phase within the reset interval");
    return;
  }
  TrainerState s = p.state;
  int n = 0;
  for (auto _ : state) {
    analysis::step_trainer(ctx, s, p.controls, dt);
    benchmark::DoNotOptimize(s);
    if (++n == p.reset) {
      n = 0;
      s = p.state;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(analysis::trainer_phase_name(p.phase)));
}

void BM_TrainerFrameNormalFlight(benchmark::State& state) { frames(state, normal_flight); }
void BM_TrainerFrameEntry(benchmark::State& state) { frames(state, entry); }
void BM_TrainerFrameDeveloped(benchmark::State& state) { frames(state, developed); }
void BM_TrainerFrameRecovery(benchmark::State& state) { frames(state, recovery); }

BENCHMARK(BM_TrainerFrameNormalFlight)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_TrainerFrameEntry)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_TrainerFrameDeveloped)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_TrainerFrameRecovery)->Unit(benchmark::kNanosecond);

// The whole Table A2 card: every flight once per seed, every item checked.
void BM_TrainerAcceptanceTableA2TwentySeeds(benchmark::State& state) {
  const TrainerContext ctx = context();
  const analysis::TrainerCard card = trainers::read_trainer_card(load_json("data/cards/ta4j-table-a2.json"));
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t i = 1; i <= 20; ++i) seeds.push_back(i);
  double frames_run = 0.0, flights = 0.0;
  bool passed = true;
  for (auto _ : state) {
    const analysis::AcceptanceResult r = analysis::run_acceptance(ctx, card, seeds);
    benchmark::DoNotOptimize(r.passed);
    passed = passed && r.passed;
    frames_run += static_cast<double>(r.frames);
    flights += static_cast<double>(r.flights_flown);
  }
  if (!passed) state.SkipWithError("Table A2 did not pass");
  state.counters["flights"] = benchmark::Counter(flights, benchmark::Counter::kAvgIterations);
  state.counters["frames"] = benchmark::Counter(frames_run, benchmark::Counter::kAvgIterations);
  // Wall-clock per frame flown, the metrics and checks included.
  state.counters["s_per_frame"] =
      benchmark::Counter(frames_run, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TrainerAcceptanceTableA2TwentySeeds)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace rotary::bench_trainer_frame

BENCHMARK_MAIN();

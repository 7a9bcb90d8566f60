// The 6-DOF with the GTM T2 simulation model (static, rotary, control and forced-
// oscillation tables), RK4 at 120 Hz, a developed pro-spin right spin started on the
// predicted mode. Reported: simulated seconds per wall-clock second (goal ≥ 3000).
// The same on aerodynamics built from GTM's four rotary-balance tables (blended
// between control settings) plus its forced-oscillation tables, as an engineer flies
// the tunnel's own data.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "analysis/aero/dataset_aero_model.hpp"
#include "analysis/aero/oscillation_table.hpp"
#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/prediction/spin_prediction.hpp"
#include "analysis/simulation/sixdof.hpp"
#include "tests/support/gtm_models.hpp"

using namespace rotary::analysis;

namespace {

RotaryDataset gtm_dataset(const char* file) {
  const auto table = parse_coefficient_table(rotary::test::read_text(rotary::test::gtm_dir() / file));
  RotaryDataset d{file, table.rows.front().point.controls, {}};
  for (const auto& r : table.rows) d.points.push_back(r.point);
  return d;
}

AeroModelPtr gtm_datasets_model() {
  DatasetAeroInputs in;
  for (const char* f : {"rb_neutral.csv", "rb_prospin_right.csv", "rb_recovery_right.csv", "rb_rudder_right.csv"}) {
    in.datasets.push_back(gtm_dataset(f));
  }
  for (const char* f : {"osc_roll_rate_increment.csv", "osc_pitch_rate_increment.csv", "osc_yaw_rate_increment.csv"}) {
    in.increments.push_back(without_zero_rate_offset(
        parse_oscillation_table(rotary::test::read_text(rotary::test::gtm_dir() / f), f).term));
  }
  return std::make_shared<const DatasetAeroModel>(std::move(in));
}

SimulationInputs gtm_spin(double duration_s) {
  SpinPredictionInputs pin;
  pin.points = gtm_dataset("rb_prospin_right.csv").points;
  pin.reference = rotary::test::gtm_reference();
  pin.mass_case = rotary::test::gtm_full_fuel();
  const auto modes = predict_spins(pin).modes;
  const auto mode = std::find_if(modes.begin(), modes.end(),
                                 [](const SpinMode& m) { return m.direction == SpinDirection::right && m.stable; });
  if (mode == modes.end()) throw std::runtime_error("no stable right mode");
  SimulationInputs in;
  in.reference = pin.reference;
  in.mass_case = pin.mass_case;
  in.aero = rotary::test::gtm_simulation_model();
  in.initial = initial_state_on_mode(*mode, in.reference, in.mass_case.altitude_m);
  in.controls = ControlSchedule::held({-20.0, 0.0, -30.0});
  in.duration_s = duration_s;
  in.output_interval_s = 0.05;
  return in;
}

// Seconds of flight per second of the benchmark's (wall-clock) time.
void fly(benchmark::State& state, const SimulationInputs& in) {
  double simulated_s = 0.0;
  for (auto _ : state) {
    const TimeHistory h = simulate(in);
    benchmark::DoNotOptimize(h.rows.back().alpha_deg);
    simulated_s += in.duration_s;
  }
  state.counters["x_real_time"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}

void BM_SixDofGtmRk4At120Hz(benchmark::State& state) { fly(state, gtm_spin(30.0)); }
BENCHMARK(BM_SixDofGtmRk4At120Hz)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_SixDofGtmOnDatasetsRk4At120Hz(benchmark::State& state) {
  SimulationInputs in = gtm_spin(30.0);
  in.aero = gtm_datasets_model();
  fly(state, in);
}
BENCHMARK(BM_SixDofGtmOnDatasetsRk4At120Hz)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();

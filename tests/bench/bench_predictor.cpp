// The steady-spin predictor on the GTM T2 neutral table (4347 points), both
// directions, from the points as a dataset gives them (combining repeats, CG
// transfer, all three steps and the figure curves). Goal: median ≤ 200 µs.
#include <benchmark/benchmark.h>

#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/prediction/spin_prediction.hpp"
#include "tests/support/test_paths.hpp"

using namespace rotary::analysis;

namespace {

void BM_PredictGtmNeutral(benchmark::State& state) {
  const auto table = parse_coefficient_table(rotary::test::read_text(rotary::test::gtm_dir() / "rb_neutral.csv"));
  SpinPredictionInputs in;
  for (const auto& r : table.rows) in.points.push_back(r.point);
  in.reference = {2.08751424, 0.5482951614720001, 0.27898344, 0.25};
  in.mass_case = {"full fuel, gear up", 26.1949593675,       1.65545371695, 6.311332557250001,
                  7.57495488665,        0.37149411830000006, 0.2199,        1219.2};
  std::size_t modes = 0;
  for (auto _ : state) {
    const auto p = predict_spins(in);
    modes = p.modes.size();
    benchmark::DoNotOptimize(p);
  }
  state.counters["modes"] = static_cast<double>(modes);
  state.counters["points"] = static_cast<double>(in.points.size());
}
BENCHMARK(BM_PredictGtmNeutral)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();

// Import throughput: the GTM T2 neutral table (4347 rows) through HTTP into rotaryd,
// against plain prepared SQLite inserts of the same rows into the same schema with
// the same durability (WAL, synchronous=FULL, one transaction per table), measured in
// the same run. Also the CSV parse alone, to show where the time goes.
#include <benchmark/benchmark.h>

#include <csignal>
#include <cstdio>
#include <map>

#include "analysis/aircraft/coefficient_table.hpp"
#include "schema/migrations.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/migrations.hpp"
#include "server/store/sqlite.hpp"
#include "tests/support/daemon_process.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/client/http_client.hpp"

namespace {

using namespace rotary;

const std::string& table_text() {
  static const std::string t = test::read_text(test::gtm_dir() / "rb_neutral.csv");
  return t;
}

void BM_ParseTable(benchmark::State& state) {
  std::size_t rows = 0;
  for (auto _ : state) {
    const auto t = analysis::parse_coefficient_table(table_text());
    rows += t.rows.size();
    benchmark::DoNotOptimize(t.rows.data());
  }
  state.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParseTable)->Unit(benchmark::kMillisecond);

void BM_PlainSqliteInsert(benchmark::State& state) {
  const auto table = analysis::parse_coefficient_table(table_text());
  test::TempDir dir("rotary-bench");
  store::Connection c((dir.path() / "plain.db").string(), store::Connection::Mode::read_write_create);
  c.exec("PRAGMA journal_mode = WAL");
  c.exec("PRAGMA synchronous = FULL");
  c.exec("PRAGMA foreign_keys = ON");
  store::apply_migrations(c, schema::migration_files());
  c.exec("INSERT INTO aircraft(name, span_m, area_m2, chord_m, mrc_x_frac_chord) VALUES ('b', 1, 1, 1, 0.25)");
  c.exec("INSERT INTO configuration(aircraft_id, name) VALUES (1, 'complete')");
  std::size_t rows = 0;
  // A dataset is one configuration at one control setting: each round its own.
  double elevator_deg = 0.0;
  for (auto _ : state) {
    store::Transaction tx(c);
    elevator_deg += 1e-3;
    store::Statement(c, "INSERT INTO dataset(configuration_id, de_deg, source) VALUES (1, ?, 'bench')")
        .bind(1, elevator_deg)
        .run();
    const auto ds = c.last_insert_rowid();
    store::Statement st(c,
                        "INSERT INTO test_point(dataset_id, seq, alpha_deg, beta_deg, omega_b_2v, de_deg, da_deg, "
                        "dr_deg, cx, cy, cz, c_roll, c_pitch, c_yaw, c_lift, c_drag, source) "
                        "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    std::int64_t seq = 0;
    for (const auto& r : table.rows) {
      const auto& p = r.point;
      const auto& k = p.coefficients;
      st.reset();
      st.bind(1, ds).bind(2, ++seq).bind(3, p.alpha_deg).bind(4, p.beta_deg).bind(5, p.omega_b_2v);
      st.bind(6, p.controls.de_deg).bind(7, p.controls.da_deg).bind(8, p.controls.dr_deg);
      st.bind(9, k.cx).bind(10, k.cy).bind(11, k.cz).bind(12, k.cl).bind(13, k.cm).bind(14, k.cn);
      st.bind(15, p.lift_drag.c_lift).bind(16, p.lift_drag.c_drag).bind(17, "bench");
      st.run();
    }
    tx.commit();
    rows += table.rows.size();
  }
  state.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlainSqliteInsert)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ImportThroughHttp(benchmark::State& state) {
  test::TempDir dir("rotary-bench");
  test::DaemonProcess daemon(dir.path() / "var", {"--log-level", "warn"});
  daemon.start();
  client::HttpClient c(daemon.url());
  c.set_bearer_token(daemon.token("operator"));
  const auto created = c.post_json("/api/v1/aircraft", test::read_text(test::gtm_dir() / "aircraft.json"));
  if (created.status != 201) {
    state.SkipWithError("cannot create the aircraft");
    return;
  }
  std::size_t rows = 0;
  for (auto _ : state) {
    const auto r = c.request("POST", "/api/v1/aircraft/1/import", table_text(), "text/csv");
    if (r.status != 201) {
      state.SkipWithError(("import failed: " + r.body).c_str());
      break;
    }
    rows += 4347;
  }
  state.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
  daemon.signal(SIGTERM);
  daemon.wait();
}
BENCHMARK(BM_ImportThroughHttp)->Unit(benchmark::kMillisecond)->UseRealTime();

// Prints the ratio of the two rates after the usual console output.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      const auto it = r.counters.find("rows_per_s");
      if (it == r.counters.end()) continue;
      // With repetitions, the median of the repetitions; else the single run.
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (median || (r.run_type == Run::RT_Iteration && !rates_.contains(r.run_name.function_name))) {
        rates_[r.run_name.function_name] = it->second;
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (rates_.contains("BM_ImportThroughHttp") && rates_.contains("BM_PlainSqliteInsert")) {
      std::printf("\nimport through HTTP: %.0f rows/s; plain SQLite inserts: %.0f rows/s; ratio %.2f\n",
                  rates_["BM_ImportThroughHttp"], rates_["BM_PlainSqliteInsert"],
                  rates_["BM_ImportThroughHttp"] / rates_["BM_PlainSqliteInsert"]);
    }
  }

 private:
  std::map<std::string, double> rates_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}

// The pure request path (router, auth, SQLite read, JSON) without sockets: how much
// of a request's cost is ours rather than the network's.
#include <benchmark/benchmark.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "server/api/auth.hpp"
#include "server/api/metrics.hpp"
#include "server/api/router.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"
#include "tests/support/daemon_process.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using namespace rotary;

struct World {
  test::TempDir dir{"rotary-bench-router"};
  store::Store store{{(dir.path() / "b.db").string()}};
  api::TokenRegistry tokens;
  api::Metrics metrics;
  std::shared_ptr<spdlog::logger> log =
      std::make_shared<spdlog::logger>("bench", std::make_shared<spdlog::sinks::null_sink_mt>());
  api::Services services{store, tokens, metrics, log, "bench"};
  api::Router router{services, api::api_routes()};
  std::string token = api::generate_token();

  World() {
    store.write([&](store::Connection& c) { store::insert_token(c, "b", store::Role::admin, api::sha256_hex(token)); });
    tokens.replace(store.read([](store::Connection& c) { return store::list_active_tokens(c); }));
    const auto created = router.handle(request(api::Method::post, "/api/v1/aircraft",
                                               test::read_text(test::gtm_dir() / "aircraft.json"), "application/json"));
    const auto imported = router.handle(request(api::Method::post, "/api/v1/aircraft/1/import",
                                                test::read_text(test::gtm_dir() / "rb_neutral.csv"), "text/csv"));
    if (created.status != 201 || imported.status != 201) throw std::runtime_error("bench set-up failed");
  }

  [[nodiscard]] api::Request request(api::Method m, std::string target, std::string body = {},
                                     std::string content_type = {}) const {
    api::Request r;
    r.method = m;
    r.target = std::move(target);
    r.request_id = "bench";
    r.headers.push_back({"host", "127.0.0.1:8080"});
    r.headers.push_back({"authorization", "Bearer " + token});
    if (!content_type.empty()) r.headers.push_back({"content-type", content_type});
    r.headers.push_back({"content-length", std::to_string(body.size())});
    r.body = std::move(body);
    return r;
  }
};

World& world() {
  static World w;
  return w;
}

void BM_RouterGetDataset(benchmark::State& state) {
  auto& w = world();
  const auto req = w.request(api::Method::get, "/api/v1/datasets/1");
  for (auto _ : state) {
    auto resp = w.router.handle(req);
    if (resp.status != 200) state.SkipWithError("not 200");
    benchmark::DoNotOptimize(resp.body.data());
  }
}
BENCHMARK(BM_RouterGetDataset);

void BM_RouterNotFound(benchmark::State& state) {
  auto& w = world();
  const auto req = w.request(api::Method::get, "/api/v1/nothing");
  for (auto _ : state) {
    auto resp = w.router.handle(req);
    benchmark::DoNotOptimize(resp.body.data());
  }
}
BENCHMARK(BM_RouterNotFound);

void BM_TokenAuthentication(benchmark::State& state) {
  auto& w = world();
  for (auto _ : state) benchmark::DoNotOptimize(w.tokens.authenticate(w.token));
}
BENCHMARK(BM_TokenAuthentication);

}  // namespace

BENCHMARK_MAIN();

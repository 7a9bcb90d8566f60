#include "server/daemon/app.hpp"

#include <spdlog/spdlog.h>

#include <boost/json/object.hpp>
#include "server/json/json_text.hpp"

#include <csignal>
#include <cstdio>

#include "server/api/auth.hpp"
#include "server/api/metrics.hpp"
#include "server/api/router.hpp"
#include "server/api/web_root.hpp"
#include "server/daemon/data_dir.hpp"
#include "server/daemon/logging.hpp"
#include "server/events/event_hub.hpp"
#include "server/net/acquisition_server.hpp"
#include "server/net/http_server.hpp"
#include "server/net/io_runtime.hpp"
#include "server/runs/prediction_service.hpp"
#include "server/runs/run_manager.hpp"
#include "server/simulations/simulation_service.hpp"
#include "server/store/migrations.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::daemon {
namespace {

// On first start (no tokens at all) one token per role is made; the clear tokens are
// written once to tokens.json, before the hashes are committed, so a crash between
// the two leaves no token that nobody knows.
void bootstrap_tokens(store::Store& store, api::TokenRegistry& registry, const DataDir& dir, spdlog::logger& log) {
  const auto existing = store.read([](store::Connection& c) { return store::count_tokens(c); });
  if (existing == 0) {
    struct NewToken {
      store::Role role;
      std::string clear;
    };
    std::vector<NewToken> fresh;
    boost::json::object file;
    for (auto role : {store::Role::admin, store::Role::operator_, store::Role::engineer}) {
      fresh.push_back({role, api::generate_token()});
      file[store::role_name(role)] = fresh.back().clear;
    }
    dir.write_private(dir.tokens_file(), json::to_json_text(file) + "\n");
    store.write([&](store::Connection& c) {
      for (const auto& t : fresh) {
        const auto id = store::insert_token(c, std::string(store::role_name(t.role)) + " (first start)", t.role,
                                            api::sha256_hex(t.clear));
        store::AuditEntry e;
        e.action = "token.bootstrap";
        e.target = "tokens/" + std::to_string(id);
        store::append_audit(c, e);
      }
    });
    log.info("created one API token per role; the clear tokens are in {} (mode 0600)", dir.tokens_file().string());
  } else if (std::filesystem::exists(dir.tokens_file())) {
    log.info("API tokens of the first start are in {}", dir.tokens_file().string());
  } else {
    log.info("{} API tokens are stored; the first-start token file was removed", existing);
  }
  registry.replace(store.read([](store::Connection& c) { return store::list_active_tokens(c); }));
}

}  // namespace

int run_daemon(const DaemonOptions& o) {
  std::unique_ptr<DataDir> dir;
  try {
    dir = std::make_unique<DataDir>(o.data_dir);
  } catch (const DataDirError& e) {
    std::fprintf(stderr, "rotaryd: %s\n", e.what());
    return 1;
  }
  const Loggers logs = make_loggers(dir->log_dir(), o.log_level, o.console_log_level);
  try {
    store::Store store({dir->database().string()});
    logs.main->info("database {} at schema version {}{}", dir->database().string(), store.schema_version(),
                    store.schema_version_at_open() == store.schema_version()
                        ? std::string()
                        : " (migrated from " + std::to_string(store.schema_version_at_open()) + ")");
    api::TokenRegistry tokens;
    bootstrap_tokens(store, tokens, *dir, *logs.main);
    api::Metrics metrics;
    events::EventHub hub;
    runs::PredictionService predictions(store, hub, logs.main);
    runs::RunManagerOptions run_options;
    run_options.raw_retention_days = o.raw_retention_days;
    run_options.dataset_changed = [&predictions](store::Id id) { predictions.dataset_changed(id); };
    runs::RunManager run_manager(store, hub, logs.acquisition, run_options);
    simulations::SimulationServiceOptions sim_options;
    sim_options.threads = static_cast<std::size_t>(o.simulation_threads);
    simulations::SimulationService sims(store, hub, logs.main, sim_options);
    const api::WebRoot web(o.web_dir);
    if (!web.built())
      logs.main->warn("no dashboard at {}: / answers 404 until it is built (cd web && npm ci && npm run build)",
                      o.web_dir);
    api::Services services{store,        tokens, metrics,      logs.main, ROTARY_VERSION,
                           &run_manager, &hub,   &predictions, &sims,     &web};
    const api::Router router(services, api::api_routes());

    net::IoRuntime io(o.io_threads);
    net::HttpServerOptions http_options;
    http_options.address = o.http.address;
    http_options.port = o.http.port;
    http_options.handler_threads = o.handler_threads;
    http_options.header_timeout = std::chrono::milliseconds(o.header_timeout_ms);
    http_options.idle_timeout = std::chrono::milliseconds(o.idle_timeout_ms);
    auto http_log = logs.http;
    net::HttpServer http(
        io, router, http_options,
        [&metrics, http_log](const net::RequestRecord& r) {
          metrics.observe_request(r.route.empty() ? std::string_view("unmatched") : r.route, r.method, r.status,
                                  r.duration_s);
          http_log->info("{} {} {} {} {:.3f}ms {}", r.request_id, r.method, r.path, r.status, r.duration_s * 1e3,
                         r.remote);
        },
        logs.http);
    net::AcquisitionServerOptions acq_options;
    acq_options.address = o.acquisition.address;
    acq_options.port = o.acquisition.port;
    acq_options.ingest_threads = o.ingest_threads;
    acq_options.server_name = std::string("rotaryd ") + ROTARY_VERSION;
    net::AcquisitionServer acquisition(io, run_manager, acq_options, logs.acquisition);
    std::atomic<bool> stopping{false};
    auto stop = [&] {
      if (stopping.exchange(true)) return;
      logs.main->info("stopping: no new connections; waiting up to {} ms for requests in flight", o.shutdown_grace_ms);
      acquisition.shutdown();
      hub.close_all();
      http.shutdown(std::chrono::milliseconds(o.shutdown_grace_ms), [&](bool clean) {
        if (!clean) logs.main->warn("requests still running at the end of the grace period were cut off");
        io.stop();
      });
    };
    // Before the port is announced: whoever reads the port file may signal at once.
    io.on_signals({SIGINT, SIGTERM}, [&](int sig) {
      logs.main->info("signal {} received", sig);
      stop();
    });
    std::uint16_t acquisition_port = 0;
    try {
      acquisition_port = acquisition.start();
    } catch (const std::exception& e) {
      logs.main->critical("cannot listen for rigs on {}:{}: {}", o.acquisition.address, o.acquisition.port, e.what());
      return 1;
    }
    dir->write_acquisition_port(acquisition_port);
    predictions.start();
    run_manager.start();
    if (const auto n = sims.recover()) {
      logs.main->info("{} simulations left queued or running are queued again", n);
    }
    sims.start();
    std::uint16_t port = 0;
    try {
      port = http.start();
    } catch (const std::exception& e) {
      logs.main->critical("cannot listen for HTTP on {}:{}: {}", o.http.address, o.http.port, e.what());
      return 1;
    }
    const std::string url = "http://" + o.http.address + ":" + std::to_string(port);
    logs.main->info("rotaryd {} serving {} (data {})", ROTARY_VERSION, url, dir->root().string());
    logs.main->info("rigs connect to {}:{}", o.acquisition.address, acquisition_port);
    std::printf("rotaryd: listening on %s (rigs on %s:%u)\n", url.c_str(), o.acquisition.address.c_str(),
                static_cast<unsigned>(acquisition_port));
    std::fflush(stdout);
    // Last: whoever waits for the port file may read the line above as soon as it appears.
    dir->write_port(port);

    io.run();
    run_manager.stop();
    predictions.stop();
    sims.stop();
    dir->remove_port();
    store.stop();
    logs.main->info("stopped; database closed");
    return 0;
  } catch (const store::SchemaError& e) {
    logs.main->critical("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    logs.main->critical("cannot run: {}", e.what());
    return 1;
  }
}

}  // namespace rotary::daemon

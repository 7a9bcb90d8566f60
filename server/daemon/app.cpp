#include "server/daemon/app.hpp"

#include <spdlog/spdlog.h>

#include <boost/json/object.hpp>
#include <boost/json/serialize.hpp>

#include <csignal>
#include <cstdio>
#include <filesystem>

#include "server/api/auth.hpp"
#include "server/api/export_limit.hpp"
#include "server/api/metrics.hpp"
#include "server/api/router.hpp"
#include "server/api/web_root.hpp"
#include "server/daemon/data_dir.hpp"
#include "server/daemon/logging.hpp"
#include "server/events/event_hub.hpp"
#include "server/json/json_text.hpp"
#include "server/net/acquisition_server.hpp"
#include "server/net/http_server.hpp"
#include "server/net/io_runtime.hpp"
#include "server/runs/prediction_service.hpp"
#include "server/runs/rig_keys.hpp"
#include "server/runs/run_manager.hpp"
#include "server/simulations/simulation_service.hpp"
#include "server/store/maintenance.hpp"
#include "server/store/migrations.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"
#include "server/trainers/session_service.hpp"
#include "server/trainers/trainer_flight_request.hpp"
#include "server/trainers/trainer_service.hpp"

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

// Every part of the daemon, declared in the order they are built (and destroyed in
// reverse): the store first, the sockets last.
class Daemon {
 public:
  Daemon(const DaemonOptions& o, DataDir& dir, const Loggers& logs)
      : o_(o),
        dir_(dir),
        logs_(logs),
        store_({dir.database().string()}),
        predictions_(store_, hub_, logs.main),
        run_manager_(store_, hub_, logs.acquisition, run_options()),
        sims_(store_, hub_, logs.main, simulation_options()),
        trainers_(store_, sims_, hub_, logs.main),
        sessions_(store_, hub_, logs.main),
        web_(o.web_dir),
        exports_(static_cast<std::size_t>(o.max_exports)),
        services_{store_,        tokens_, metrics_, logs.main, ROTARY_VERSION, &run_manager_, &hub_,
                  &predictions_, &sims_,  &web_,    &exports_, &trainers_,     &sessions_},
        router_(services_, api::api_routes()),
        io_(o.io_threads),
        http_(io_, router_, http_options(), request_logger(), logs.http),
        rig_keys_(store_),
        acquisition_(io_, run_manager_, rig_keys_, acquisition_options(), logs.acquisition) {}

  // Until SIGINT or SIGTERM; the exit code.
  int run();

 private:
  runs::RunManagerOptions run_options() {
    runs::RunManagerOptions r;
    r.raw_retention_days = o_.raw_retention_days;
    r.dataset_changed = [this](store::Id id) { predictions_.dataset_changed(id); };
    return r;
  }
  simulations::SimulationServiceOptions simulation_options() const {
    simulations::SimulationServiceOptions s;
    s.threads = static_cast<std::size_t>(o_.simulation_threads);
    return s;
  }
  net::HttpServerOptions http_options() const {
    net::HttpServerOptions h;
    h.listen.address = o_.http.address;
    h.listen.port = o_.http.port;
    h.handler_threads = o_.handler_threads;
    h.header_timeout = std::chrono::milliseconds(o_.header_timeout_ms);
    h.idle_timeout = std::chrono::milliseconds(o_.idle_timeout_ms);
    return h;
  }
  net::AcquisitionServerOptions acquisition_options() {
    net::AcquisitionServerOptions a;
    a.listen.address = o_.acquisition.address;
    a.listen.port = o_.acquisition.port;
    a.ingest_threads = o_.ingest_threads;
    a.listen.max_connections = static_cast<std::size_t>(o_.max_rigs);
    a.hello_timeout = std::chrono::milliseconds(o_.rig_hello_timeout_ms);
    a.min_rate_bytes_s = static_cast<std::size_t>(o_.rig_min_rate_bytes_s);
    a.max_point_bytes = static_cast<std::size_t>(o_.rig_max_point_mib) << 20;
    a.max_open_point_bytes = static_cast<std::size_t>(o_.rig_max_open_points_mib) << 20;
    a.server_name = std::string("rotaryd ") + ROTARY_VERSION;
    a.audit = [this](const net::RigSessionAudit& r) { audit_rig_session(r); };
    return a;
  }
  void audit_rig_session(const net::RigSessionAudit& r) {
    boost::json::object detail{{"peer", r.peer},
                               {"reason", r.reason},
                               {"points_acknowledged", r.points_acknowledged},
                               {"samples", r.samples},
                               {"seconds", r.seconds}};
    if (r.refusals_not_audited > 0) detail["refusals_not_audited"] = r.refusals_not_audited;
    store::AuditEntry e;
    e.action = r.authenticated ? "rig.session" : "rig.refused";
    e.target = r.rig_id.empty() ? std::string("rigs") : "rigs/" + r.rig_id;
    e.detail_json = boost::json::serialize(detail);
    store_.write([&](store::Connection& c) { return store::append_audit(c, e); });
  }
  // The access log and the metrics, per answered request.
  net::RequestObserver request_logger() {
    return [this, log = logs_.http](const net::RequestRecord& r) {
      metrics_.observe_request(r.route.empty() ? std::string_view("unmatched") : r.route, r.method, r.status,
                               r.duration_s);
      log->info("{} {} {} {} {:.3f}ms {}", r.request_id, r.method, r.path, r.status, r.duration_s * 1e3, r.remote);
    };
  }
  void log_start() const;
  void stop();
  bool start_services();

  const DaemonOptions& o_;
  DataDir& dir_;
  const Loggers& logs_;
  store::Store store_;
  api::TokenRegistry tokens_;
  api::Metrics metrics_;
  events::EventHub hub_;
  runs::PredictionService predictions_;
  runs::RunManager run_manager_;
  simulations::SimulationService sims_;
  trainers::TrainerService trainers_;
  trainers::SessionService sessions_;
  const api::WebRoot web_;
  api::ExportLimit exports_;
  api::Services services_;
  const api::Router router_;
  net::IoRuntime io_;
  net::HttpServer http_;
  runs::StoredRigKeys rig_keys_;
  net::AcquisitionServer acquisition_;
  std::atomic<bool> stopping_{false};
};

void Daemon::log_start() const {
  auto& log = *logs_.main;
  log.info("database {} at schema version {}{}", dir_.database().string(), store_.schema_version(),
           store_.schema_version_at_open() == store_.schema_version()
               ? std::string()
               : " (migrated from " + std::to_string(store_.schema_version_at_open()) + ")");
  if (!web_.built()) {
    log.warn("no dashboard at {}: / answers 404 until it is built (cd web && npm ci && npm run build)", o_.web_dir);
  }
}

// No new connections; requests in flight get the grace period, then the io threads stop.
void Daemon::stop() {
  if (stopping_.exchange(true)) return;
  logs_.main->info("stopping: no new connections; waiting up to {} ms for requests in flight", o_.shutdown_grace_ms);
  acquisition_.shutdown();
  hub_.close_all();
  http_.shutdown(std::chrono::milliseconds(o_.shutdown_grace_ms), [this](bool clean) {
    if (!clean) logs_.main->warn("requests still running at the end of the grace period were cut off");
    io_.stop();
  });
}

// The rig port, the workers, then HTTP; the port files announce each once it listens.
bool Daemon::start_services() {
  std::uint16_t acquisition_port = 0;
  try {
    acquisition_port = acquisition_.start();
  } catch (const std::exception& e) {
    logs_.main->critical("cannot listen for rigs on {}:{}: {}", o_.acquisition.address, o_.acquisition.port, e.what());
    return false;
  }
  dir_.write_acquisition_port(acquisition_port);
  predictions_.start();
  run_manager_.start();
  // Trainer flights are simulations too: taken up again knowing their kind.
  sims_.set_preparer(trainers::prepare_any_simulation_text);
  if (const auto n = sims_.recover()) logs_.main->info("{} simulations left queued or running are queued again", n);
  sims_.start();
  if (const auto n = trainers_.fail_interrupted()) logs_.main->info("{} trainer jobs left unfinished are failed", n);
  trainers_.start();
  sessions_.start();
  std::uint16_t port = 0;
  try {
    port = http_.start();
  } catch (const std::exception& e) {
    logs_.main->critical("cannot listen for HTTP on {}:{}: {}", o_.http.address, o_.http.port, e.what());
    return false;
  }
  const std::string url = "http://" + o_.http.address + ":" + std::to_string(port);
  logs_.main->info("rotaryd {} serving {} (data {})", ROTARY_VERSION, url, dir_.root().string());
  logs_.main->info("rigs connect to {}:{}", o_.acquisition.address, acquisition_port);
  std::printf("rotaryd: listening on %s (rigs on %s:%u)\n", url.c_str(), o_.acquisition.address.c_str(),
              static_cast<unsigned>(acquisition_port));
  std::fflush(stdout);
  // Last: whoever waits for the port file may read the line above as soon as it appears.
  dir_.write_port(port);
  return true;
}

// Damage found at start: nothing is written into the file, and the message says how
// to get back to a good database.
std::string damaged_message(const std::filesystem::path& db, const std::string& problem) {
  return "the database " + db.string() + " is damaged (" + problem +
         "); rotaryd will not write into it. To recover: move it aside and restore the last backup into an empty "
         "data directory (rotaryd --data-dir NEW_DIR --restore BACKUP.db; backups come from rotaryctl backup FILE), "
         "or salvage what SQLite can read (sqlite3 rotary.db .recover | sqlite3 recovered.db)";
}

int Daemon::run() {
  log_start();
  // A quick check of every page before anything is served or written.
  const auto check = store_.check(store::CheckKind::quick);
  if (!check.ok) {
    logs_.main->critical("{}", damaged_message(dir_.database(), check.problems.front()));
    return 1;
  }
  logs_.main->info("database quick_check ok in {:.2f} s", check.seconds);
  for (const auto& w : dir_.exposure_warnings()) logs_.main->warn("{}", w);
  bootstrap_tokens(store_, tokens_, dir_, *logs_.main);
  // Before a port is announced: whoever reads the port file may signal at once.
  io_.on_signals({SIGINT, SIGTERM}, [this](int sig) {
    logs_.main->info("signal {} received", sig);
    stop();
  });
  if (!start_services()) return 1;
  io_.run();
  acquisition_.drain();
  run_manager_.stop();
  predictions_.stop();
  sessions_.stop();  // what the sockets' closing left live is ended and kept
  trainers_.stop();
  sims_.stop();
  dir_.remove_port();
  store_.stop();
  logs_.main->info("stopped; database closed");
  return 0;
}

}  // namespace

// The data directory, locked; null (the reason printed) when it cannot be used.
std::unique_ptr<DataDir> open_data_dir(const DaemonOptions& o) {
  try {
    return std::make_unique<DataDir>(o.data_dir);
  } catch (const DataDirError& e) {
    std::fprintf(stderr, "rotaryd: %s\n", e.what());
    return nullptr;
  }
}

// rotaryd --restore FILE: a backup checked and copied into an empty data directory.
int restore_backup(const DaemonOptions& o) {
  const std::filesystem::path backup = *o.restore;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(backup, ec)) {
    std::fprintf(stderr, "rotaryd: --restore %s: no such file\n", backup.c_str());
    return 1;
  }
  const auto dir = open_data_dir(o);
  if (!dir) return 1;
  if (std::filesystem::exists(dir->database(), ec) && std::filesystem::file_size(dir->database(), ec) > 0) {
    std::fprintf(stderr, "rotaryd: %s holds a database already: restore only into an empty data directory\n",
                 dir->root().c_str());
    return 1;
  }
  const auto check = store::check_database_file(backup, store::CheckKind::full);
  if (!check.ok) {
    std::fprintf(stderr, "rotaryd: --restore %s: the backup is damaged (%s)\n", backup.c_str(),
                 check.problems.front().c_str());
    return 1;
  }
  const auto partial = dir->database().string() + ".restoring";
  std::filesystem::copy_file(backup, partial, std::filesystem::copy_options::overwrite_existing, ec);
  for (const char* side : {"-wal", "-shm"}) std::filesystem::remove(dir->database().string() + side);
  if (!ec) std::filesystem::permissions(partial, std::filesystem::perms(0600), ec);
  if (!ec) std::filesystem::rename(partial, dir->database(), ec);  // whole or not at all
  if (ec) {
    std::filesystem::remove(partial);
    std::fprintf(stderr, "rotaryd: cannot restore into %s: %s\n", dir->root().c_str(), ec.message().c_str());
    return 1;
  }
  std::printf("rotaryd: restored %s (integrity_check ok in %.2f s) into %s; start rotaryd --data-dir %s\n",
              backup.c_str(), check.seconds, dir->database().c_str(), dir->root().c_str());
  return 0;
}

int run_daemon(const DaemonOptions& o) {
  if (o.restore) return restore_backup(o);
  const auto dir = open_data_dir(o);
  if (!dir) return 1;
  const Loggers logs = make_loggers(dir->log_dir(), o.log_level, o.console_log_level);
  dir->create_private_database();
  try {
    Daemon daemon(o, *dir, logs);
    return daemon.run();
  } catch (const store::SchemaError& e) {
    logs.main->critical("{}", e.what());
    return 1;
  } catch (const store::SqliteError& e) {
    if (e.is_corrupt()) {
      logs.main->critical("{}", damaged_message(dir->database(), e.what()));
    } else {
      logs.main->critical("cannot open the database {}: {}", dir->database().string(), e.what());
    }
    return 1;
  } catch (const std::exception& e) {
    logs.main->critical("cannot run: {}", e.what());
    return 1;
  }
}

}  // namespace rotary::daemon

// rotary-rig-sim: the simulated rotary-balance rig as a process of its own. It
// fetches a run (external source) from rotaryd over HTTP, builds the very rig that
// rotaryd would run in-process for the same seed, and streams it over TCP from the
// run's first unfinished point, waiting for each point's acknowledgement.
#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "acquisition/rig_auth.hpp"
#include "acquisition/rig_simulator.hpp"
#include "acquisition/run_spec.hpp"
#include "server/store/sqlite.hpp"
#include "tools/rig-sim/rig_link.hpp"
#include "tools/rotaryctl/cli.hpp"

namespace {

using namespace rotary;
using Clock = std::chrono::steady_clock;
namespace json = boost::json;

constexpr const char* usage = R"(Usage: rotary-rig-sim --run ID [options]

Streams an external run of rotaryd from a simulated rig, as rotaryd's own rig would.
  --url URL, --data-dir DIR, --token T, --token-file F   as rotaryctl (any role can read a run)
  --secret-file F           the rig's secret (rotaryctl rigs register RIG --secret-file F wrote it); required
  --acquisition HOST:PORT   rotaryd's rig port (default: DATA_DIR/rotaryd.acquisition-port, else 127.0.0.1:9090)
  --pace realtime|fast      override the run's pacing
  --preload                 generate every point before connecting (benchmarks time the ingest alone)
  --window N                points sent ahead of their acknowledgement (default 4)
  --retry-s S               after a lost connection, reconnect for this long (default 30)
  --wait-resume-s S         when the run is interrupted (rotaryd restarted), wait this long for the
                            operator's resume and carry on (default 0: exit 1 at once)
  --blob-baseline FILE      afterwards, time plain SQLite inserts of the same blocks into FILE
  --ready-file F --go-file G  (with --preload) create F once loaded, then wait for G to exist:
                            several rigs start streaming at the same moment
  --report                  print the figures as one JSON line
  --points-per-s N          start a point every 1/N s (fast generation, even pacing: latency benchmarks)
  --ack-log FILE            one line per acknowledgement: point index, steady-clock ns (CLOCK_MONOTONIC)

Exit status: 0 the run's points are all acknowledged, 1 refused (or not resumed in time), 2 usage,
3 no connection.
)";

struct Target {
  std::string host = "127.0.0.1";
  std::uint16_t port = 9090;
};

Target acquisition_target(const std::optional<std::string>& flag, const std::string& data_dir) {
  Target t;
  std::string text = flag.value_or("");
  if (text.empty() && !data_dir.empty()) {
    std::ifstream f(data_dir + "/rotaryd.acquisition-port");
    std::string port;
    if (f >> port) text = "127.0.0.1:" + port;
  }
  if (text.empty()) return t;
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) throw ctl::CliError(ctl::exit_usage, "--acquisition must be HOST:PORT");
  t.host = text.substr(0, colon);
  const int port = std::atoi(text.c_str() + colon + 1);
  if (port <= 0 || port > 65535) throw ctl::CliError(ctl::exit_usage, "--acquisition: bad port in '" + text + "'");
  t.port = static_cast<std::uint16_t>(port);
  return t;
}

std::vector<analysis::TestPoint> dataset_points(ctl::Session& s, std::int64_t id) {
  const auto v = s.call("GET", "/api/v1/datasets/" + std::to_string(id) + "/points");
  std::vector<analysis::TestPoint> out;
  for (const auto& e : v.at("points").as_array()) {
    const auto& o = e.as_object();
    analysis::TestPoint p;
    p.alpha_deg = o.at("alpha_deg").to_number<double>();
    p.beta_deg = o.at("beta_deg").to_number<double>();
    p.omega_b_2v = o.at("omega_b_2v").to_number<double>();
    p.controls = {o.at("de_deg").to_number<double>(), o.at("da_deg").to_number<double>(),
                  o.at("dr_deg").to_number<double>()};
    p.coefficients = {o.at("CX").to_number<double>(), o.at("CY").to_number<double>(), o.at("CZ").to_number<double>(),
                      o.at("Cl").to_number<double>(), o.at("Cm").to_number<double>(), o.at("Cn").to_number<double>()};
    out.push_back(p);
  }
  return out;
}

// The run, once it is the rig's turn (a queued run waits for the one before it).
json::object running_run(ctl::Session& s, std::int64_t id) {
  const auto deadline = Clock::now() + std::chrono::minutes(10);
  for (;;) {
    auto v = s.call("GET", "/api/v1/runs/" + std::to_string(id));
    auto& run = v.as_object();
    const auto state = std::string(run.at("state").as_string());
    if (run.at("source").as_string() != "external") {
      throw ctl::CliError(ctl::exit_api, "run " + std::to_string(id) + " is " +
                                             std::string(run.at("source").as_string()) + "; rotaryd streams it itself");
    }
    if (state == "running") return run;
    if (state != "queued") throw ctl::CliError(ctl::exit_api, "run " + std::to_string(id) + " is " + state);
    if (Clock::now() > deadline) throw ctl::CliError(ctl::exit_api, "run " + std::to_string(id) + " stayed queued");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

struct Figures {
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;
  std::uint32_t points = 0;
  double seconds = 0.0;
};

// The same blocks inserted into a bare table with nothing else going on: the bound
// the ingest is compared with.
double blob_baseline(const std::string& path, const std::vector<std::vector<acquisition::SampleBlock>>& points) {
  std::filesystem::remove(path);
  std::filesystem::remove(path + "-wal");
  std::filesystem::remove(path + "-shm");
  store::Connection c(path, store::Connection::Mode::read_write_create);
  c.exec("PRAGMA journal_mode = WAL");
  c.exec("PRAGMA synchronous = FULL");  // as rotaryd's store
  c.exec(
      "CREATE TABLE raw_block (run_point_id INTEGER NOT NULL, block INTEGER NOT NULL, t0_s REAL NOT NULL, "
      "samples INTEGER NOT NULL, data BLOB NOT NULL, PRIMARY KEY (run_point_id, block)) WITHOUT ROWID");
  std::uint64_t samples = 0;
  const auto t0 = Clock::now();
  std::int64_t point_id = 0;
  for (const auto& blocks : points) {
    ++point_id;
    store::Transaction tx(c);
    for (const auto& b : blocks) {
      auto& st = c.cached("INSERT INTO raw_block(run_point_id, block, t0_s, samples, data) VALUES (?,?,?,?,?)");
      st.bind(1, point_id)
          .bind(2, static_cast<std::int64_t>(b.block))
          .bind(3, b.t0_s)
          .bind(4, static_cast<std::int64_t>(b.count()))
          .bind_blob(5, b.samples.data(), b.samples.size() * sizeof(float))
          .run();
      samples += b.count();
    }
    tx.commit();
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  return static_cast<double>(samples) / s;
}

struct Options {
  std::int64_t run_id = 0;
  Target target;
  std::optional<std::string> pace;
  bool preload = false;
  std::size_t window = 4;
  double retry_s = 30.0;
  double wait_resume_s = 0.0;
  std::string secret;
  std::optional<std::string> baseline_file;
  bool report = false;
  std::optional<std::string> ready_file;
  std::optional<std::string> go_file;
  double points_per_s = 0.0;
  std::optional<std::string> ack_log;
};

Options read_options(ctl::Args& args, const std::string& data_dir) {
  Options o;
  const auto run_flag = args.take_flag("--run");
  if (!run_flag) throw ctl::CliError(ctl::exit_usage, "--run ID is required");
  o.run_id = std::atoll(run_flag->c_str());
  if (o.run_id <= 0) throw ctl::CliError(ctl::exit_usage, "--run must be a run id");
  o.target = acquisition_target(args.take_flag("--acquisition"), data_dir);
  o.pace = args.take_flag("--pace");
  o.preload = args.take_switch("--preload");
  o.window = static_cast<std::size_t>(std::atoi(args.take_flag("--window").value_or("4").c_str()));
  o.retry_s = std::atof(args.take_flag("--retry-s").value_or("30").c_str());
  o.wait_resume_s = std::atof(args.take_flag("--wait-resume-s").value_or("0").c_str());
  const auto secret_file = args.take_flag("--secret-file");
  if (!secret_file) {
    throw ctl::CliError(ctl::exit_usage,
                        "--secret-file F is required: the rig proves its secret to rotaryd (an admin registers the "
                        "rig: rotaryctl rigs register RIG --secret-file F)");
  }
  try {
    o.secret = acquisition::parse_rig_secret(ctl::read_file(*secret_file));
  } catch (const std::invalid_argument& e) {
    throw ctl::CliError(ctl::exit_usage, *secret_file + ": " + e.what());
  }
  o.baseline_file = args.take_flag("--blob-baseline");
  o.report = args.take_switch("--report");
  o.ready_file = args.take_flag("--ready-file");
  o.go_file = args.take_flag("--go-file");
  o.points_per_s = std::atof(args.take_flag("--points-per-s").value_or("0").c_str());
  o.ack_log = args.take_flag("--ack-log");
  args.finish();
  if (o.points_per_s < 0.0) throw ctl::CliError(ctl::exit_usage, "--points-per-s must be positive");
  if (o.pace && *o.pace != "realtime" && *o.pace != "fast") {
    throw ctl::CliError(ctl::exit_usage, "--pace realtime|fast");
  }
  return o;
}

// Each point's bytes from the simulated rig, made when needed (paced as the rig
// would) or all at once before connecting; the sample blocks kept for the baseline.
class PointMaker {
 public:
  using Flush = std::function<void(std::vector<std::uint8_t>&, bool)>;
  PointMaker(const acquisition::RigSimulator& sim, bool keep_blocks) : sim_(sim), keep_blocks_(keep_blocks) {}

  void make(std::size_t i, const acquisition::RigSimulator::Wait& wait, const Flush& flush) {
    std::vector<std::uint8_t> bytes;
    std::vector<acquisition::SampleBlock> kept;
    sim_.stream_point(
        i,
        [&](const acquisition::Frame& f) {
          acquisition::encode(f, bytes);
          if (keep_blocks_) {
            if (const auto* b = std::get_if<acquisition::SampleBlock>(&f)) kept.push_back(*b);
          }
          const bool end = std::holds_alternative<acquisition::PointEnd>(f);
          if (end || bytes.size() >= (std::size_t{1} << 18)) flush(bytes, end);
        },
        wait);
    if (keep_blocks_) blocks_.push_back(std::move(kept));
  }

  void preload(std::size_t first) {
    preloaded_.resize(sim_.point_count());
    for (std::size_t i = first; i < sim_.point_count(); ++i) {
      make(
          i, [](double) { return true; },
          [&](std::vector<std::uint8_t>& b, bool) {
            preloaded_[i].insert(preloaded_[i].end(), b.begin(), b.end());
            b.clear();
          });
    }
  }

  [[nodiscard]] const std::vector<std::uint8_t>* preloaded(std::size_t i) const {
    return i < preloaded_.size() ? &preloaded_[i] : nullptr;
  }
  [[nodiscard]] const std::vector<std::vector<acquisition::SampleBlock>>& blocks() const { return blocks_; }

 private:
  const acquisition::RigSimulator& sim_;
  bool keep_blocks_;
  std::vector<std::vector<std::uint8_t>> preloaded_;
  std::vector<std::vector<acquisition::SampleBlock>> blocks_;
};

// Sends points `first`… over one connection; throws rigsim::Lost if it drops.
void stream_points(rigsim::RigLink& link, const Options& o, const acquisition::RigSimulator& sim, PointMaker& maker,
                   std::size_t first, bool fast, Figures& fig) {
  const auto paced_from = Clock::now();
  for (std::size_t i = first; i < sim.point_count(); ++i) {
    if (o.points_per_s > 0.0) {
      std::this_thread::sleep_until(
          paced_from + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(static_cast<double>(i - first) / o.points_per_s)));
    }
    if (const auto* bytes = o.preload ? maker.preloaded(i) : nullptr) {
      link.send(*bytes, true);
      fig.bytes += bytes->size();
    } else {
      const auto t0 = Clock::now();
      maker.make(
          i,
          [&](double t_s) {
            if (!fast) {
              std::this_thread::sleep_until(
                  t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_s)));
            }
            return true;
          },
          [&](std::vector<std::uint8_t>& b, bool end) {
            link.send(b, end);
            fig.bytes += b.size();
            b.clear();
          });
    }
    std::fprintf(stderr, "\rrotary-rig-sim: run %lld point %zu/%zu sent", static_cast<long long>(o.run_id), i + 1,
                 sim.point_count());
  }
}

void write_ack_log(const std::string& path, const rigsim::RigLink& link) {
  std::ofstream log(path, std::ios::app);
  for (const auto& a : link.ack_times()) log << a.point << ' ' << a.steady_ns << '\n';
  if (!log) throw ctl::CliError(ctl::exit_usage, "cannot write " + path);
}

std::size_t next_point(ctl::Session& http, std::int64_t run_id, std::size_t point_count) {
  const auto v = http.call("GET", "/api/v1/runs/" + std::to_string(run_id));
  const auto& np = v.at("next_point");
  return np.is_null() ? point_count : static_cast<std::size_t>(np.to_number<std::int64_t>());
}

// After a refusal: when the run was interrupted (rotaryd restarted under it) and
// --wait-resume-s allows, waits until `deadline` for the operator's resume; true
// once it runs again. A run already running again (resumed while the refusal was on
// its way) is tried again too, once a second at most, until the same deadline: a
// refusal that is the rig's own fault ends there.
bool wait_for_resume(ctl::Session& http, const Options& o, const std::string& refusal,
                     std::optional<Clock::time_point>& deadline) {
  if (o.wait_resume_s <= 0.0) return false;
  const auto path = "/api/v1/runs/" + std::to_string(o.run_id);
  std::string state = std::string(http.call("GET", path).at("state").as_string());
  if (state != "interrupted" && state != "queued" && state != "running") return false;
  if (!deadline) {
    deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.wait_resume_s));
    std::fprintf(stderr, "\nrotary-rig-sim: %s; run %lld is %s: waiting up to %.0f s for the operator's resume\n",
                 refusal.c_str(), static_cast<long long>(o.run_id), state.c_str(), o.wait_resume_s);
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  while (state != "running") {
    if (Clock::now() > *deadline || (state != "interrupted" && state != "queued")) {
      std::fprintf(stderr, "rotary-rig-sim: run %lld is %s\n", static_cast<long long>(o.run_id), state.c_str());
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    state = std::string(http.call("GET", path).at("state").as_string());
  }
  if (Clock::now() > *deadline) return false;
  std::fprintf(stderr, "rotary-rig-sim: run %lld is running; carrying on\n", static_cast<long long>(o.run_id));
  return true;
}

double unix_now() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

int run(ctl::GlobalOptions g, ctl::Args args) {
  const Options o = read_options(args, g.data_dir);
  ctl::Session http(std::move(g), "engineer");
  json::object run = running_run(http, o.run_id);
  acquisition::RunSpec spec = acquisition::run_spec_from_json(run.at("spec"));
  if (o.pace) spec.fast = *o.pace == "fast";
  if (o.points_per_s > 0.0) spec.fast = true;  // the points' own timing gives way to the even pacing
  const auto cfg = http.call("GET", "/api/v1/configurations/" + std::to_string(spec.configuration_id));
  std::vector<std::string> components;
  for (const auto& c : cfg.at("components").as_array()) components.emplace_back(c.as_string());
  const auto model = acquisition::model_geometry_from_json(cfg.at("model"));
  const auto truth =
      acquisition::truth_for(spec, components, [&] { return dataset_points(http, spec.truth.dataset_id); });
  const acquisition::RigSimulator sim(acquisition::rig_for(spec), acquisition::plan_for(o.run_id, spec, model, truth));
  PointMaker maker(sim, o.baseline_file.has_value());
  std::size_t first = static_cast<std::size_t>(run.at("points_done").to_number<std::int64_t>());
  if (o.preload) maker.preload(first);

  if (o.ready_file) std::ofstream(*o.ready_file) << "ready\n";
  if (o.go_file) {
    while (!std::filesystem::exists(*o.go_file)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  Figures fig;
  const auto t_start = Clock::now();
  const double unix_start = unix_now();
  const auto retry_window = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.retry_s));
  auto retry_until = Clock::now() + retry_window;
  std::optional<Clock::time_point> resume_deadline;  // set by the first refusal that waits
  for (;;) {
    try {
      rigsim::RigLink link(o.target.host, o.target.port, spec.rig, o.secret, o.window);
      retry_until = Clock::now() + retry_window;
      stream_points(link, o, sim, maker, first, spec.fast, fig);
      fig.points = link.drain();
      if (o.ack_log) write_ack_log(*o.ack_log, link);
      std::fprintf(stderr, "\rrotary-rig-sim: run %lld: %u points stored, %u acknowledged in all (%s)\n",
                   static_cast<long long>(o.run_id), fig.points, link.acknowledged(), link.server().c_str());
      break;
    } catch (const rigsim::Lost& e) {
      if (Clock::now() > retry_until) throw ctl::CliError(ctl::exit_connection, e.what());
      std::fprintf(stderr, "\nrotary-rig-sim: %s; reconnecting\n", e.what());
      std::this_thread::sleep_for(std::chrono::seconds(1));
      try {
        first = next_point(http, o.run_id, sim.point_count());
      } catch (const ctl::CliError&) {
        // rotaryd itself is not back yet: keep trying
      }
    } catch (const rigsim::Refused& e) {
      if (!wait_for_resume(http, o, e.what(), resume_deadline)) {
        throw ctl::CliError(ctl::exit_api, std::string("rotaryd refused the stream: ") + e.what());
      }
      first = next_point(http, o.run_id, sim.point_count());
      retry_until = Clock::now() + retry_window;
    }
  }
  fig.seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  const double unix_end = unix_now();
  const auto points = http.call("GET", "/api/v1/runs/" + std::to_string(o.run_id) + "/points");
  for (const auto& p : points.at("points").as_array()) fig.samples += p.at("samples").to_number<std::uint64_t>();
  if (o.report) {
    json::object out{{"run_id", o.run_id},         {"points", fig.points},
                     {"samples", fig.samples},     {"bytes", fig.bytes},
                     {"seconds", fig.seconds},     {"samples_per_s", static_cast<double>(fig.samples) / fig.seconds},
                     {"start_unix_s", unix_start}, {"end_unix_s", unix_end}};
    if (o.baseline_file) out["baseline_samples_per_s"] = blob_baseline(*o.baseline_file, maker.blocks());
    std::cout << json::serialize(out) << std::endl;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> argv_list(argv + 1, argv + argc);
  try {
    ctl::Args args(argv_list);
    if (args.take_switch("--help") || args.take_switch("-h") || argv_list.empty()) {
      std::cout << usage;
      return argv_list.empty() ? ctl::exit_usage : 0;
    }
    ctl::GlobalOptions g;
    g.url = args.take_flag("--url").value_or("");
    g.data_dir = args.take_flag("--data-dir").value_or("");
    g.token = args.take_flag("--token").value_or("");
    g.token_file = args.take_flag("--token-file").value_or("");
    return run(std::move(g), std::move(args));
  } catch (const ctl::CliError& e) {
    std::cerr << "\nrotary-rig-sim: " << e.what() << "\n";
    return e.code();
  } catch (const std::exception& e) {
    std::cerr << "\nrotary-rig-sim: " << e.what() << "\n";
    return 1;
  }
}

// A load tool for real-time trainer sessions (issue 17, docs/TRAINER_SESSIONS.md):
// N sessions flown at once over WebSocket, each sending control frames at a steady
// rate, and what the pilots' sockets see of the frame clock. Targets (issue 17), on
// the 2-core machine with 10 sessions at 60 Hz while a run streams into the daemon:
//   - frame period jitter |period − 1/60 s| p99 ≤ 2 ms;
//   - control frame sent → first state frame that reflects it (control_seq ≥ seq)
//     ≤ one frame period + 2 ms, p99.
//
// Every session: POST /api/v1/trainer-sessions, open its stream (Beast async
// WebSocket client; all sessions on one io_context thread), and for each state frame
// its steady-clock arrival time with its `frame` and `t_s`. Reported:
//   - the client-side inter-arrival period (mean, p50, p99, max) and the jitter
//     |period − 1/frame_hz| (p50, p99, max);
//   - the server's own period from consecutive frames' t_s (exactly one period unless
//     frames were skipped) and the frames skipped: jumps of the `frame` counter, a
//     frame the server stepped but the client never saw (conflated in the mailbox
//     because its socket had not written the previous one yet, or stepped together
//     with the next by a stepping thread that woke late: the client cannot tell which);
//   - repeated frames: a state frame with the same `frame` as the one before it (the
//     server ticked but its model stepped nothing; the next tick then steps two);
//   - the lag: arrival − t_s above its smallest value in that session, i.e. how much
//     later than in the session's best case a frame arrived relative to the model time
//     it shows. It is the server's step lateness (the stepping thread waking after the
//     frame was due) plus the delivery (io thread, socket, client) beyond the fastest;
//   - control → state latency (p50, p99, max), from the moment the control frame is
//     handed to the socket to the arrival of the first state frame whose
//     `control_seq` is at least its `seq`.
//
// NOTE: the client measures *arrival* jitter. The client runs on the same 2 cores as
// the daemon (and, in the bench script, the rig simulator), so its own scheduling —
// this io thread being runnable but not running when a frame lands — is included:
// the figures are an upper bound on the server's own jitter, never a lower one.
//
//   rotary_trainer_session_load --port P --token T --trainer ID [--host 127.0.0.1]
//     [--sessions 10] [--seconds 60] [--control-hz 10] [--frame-hz 60] [--warmup-s 1]
//     [--label TEXT] [--dump FILE.csv]
//
// The first --warmup-s seconds of each stream are left out of the figures (sockets
// still opening). Prints a human-readable summary and one JSON line starting with
// "JSON ". Exit status 0 when the sessions flew (whether or not the targets were met),
// 1 when something failed (a session could not be created or opened).
#include <boost/asio/as_tuple.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/detached.hpp>
#include <boost/asio/experimental/awaitable_operators.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tools/client/http_client.hpp"

namespace rotary::bench_trainer_session_load {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace json = boost::json;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
constexpr auto use_tuple = asio::as_tuple(asio::use_awaitable);

struct Options {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  std::string token;
  long long trainer = 0;
  int sessions = 10;
  double seconds = 60;
  double control_hz = 10;
  double frame_hz = 60;
  double warmup_s = 1;
  std::string label;
  std::string dump;
};

struct Sample {
  Clock::time_point arrival;
  double t_s;
  long long frame;
  long long control_seq;  // −1: null
};

struct Session {
  long long id = 0;
  std::string stream;  // the path with its ticket
  Clock::time_point opened{};
  bool open = false;
  bool closing = false;  // our close sent: the read ends (aborted or closed), not a failure
  std::string failure;
  std::vector<Sample> samples;
  std::deque<std::pair<long long, Clock::time_point>> pending;  // controls sent, not yet reflected
  std::vector<double> control_ms;  // control → state latency, each control sent after the warm-up
  long long controls_sent = 0;
  long long error_frames = 0;
  std::string end_reason;  // from the end frame, if one came
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "rotary_trainer_session_load: " << why
            << "\nusage: rotary_trainer_session_load --port P --token T --trainer ID [--host H] [--sessions N]"
               " [--seconds S] [--control-hz HZ] [--frame-hz HZ] [--warmup-s S] [--label TEXT] [--dump FILE]\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--host")
        o.host = value();
      else if (a == "--port")
        o.port = static_cast<std::uint16_t>(std::stoi(value()));
      else if (a == "--token")
        o.token = value();
      else if (a == "--trainer")
        o.trainer = std::stoll(value());
      else if (a == "--sessions")
        o.sessions = std::stoi(value());
      else if (a == "--seconds")
        o.seconds = std::stod(value());
      else if (a == "--control-hz")
        o.control_hz = std::stod(value());
      else if (a == "--frame-hz")
        o.frame_hz = std::stod(value());
      else if (a == "--warmup-s")
        o.warmup_s = std::stod(value());
      else if (a == "--label")
        o.label = value();
      else if (a == "--dump")
        o.dump = value();
      else
        usage("unknown option " + a);
    } catch (const std::logic_error&) {
      usage("bad value for " + a);
    }
  }
  if (o.port == 0 || o.token.empty() || o.trainer <= 0) usage("--port, --token and --trainer are required");
  if (o.sessions < 1 || o.seconds <= 0 || o.control_hz < 0 || o.frame_hz <= 0) usage("bad numbers");
  return o;
}

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct Stats {
  std::size_t n = 0;
  double mean = 0, p50 = 0, p99 = 0, max = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  // Nearest rank: the smallest value with at least p of the samples at or below it.
  auto rank = [&](double p) {
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
  };
  s.p50 = rank(0.50);
  s.p99 = rank(0.99);
  s.max = v.back();
  return s;
}

json::object to_json(const Stats& s, bool with_mean = true) {
  json::object o{{"n", s.n}, {"p50", s.p50}, {"p99", s.p99}, {"max", s.max}};
  if (with_mean) o["mean"] = s.mean;
  return o;
}

std::string fmt(double x, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

std::string line(const Stats& s, bool with_mean = true) {
  return (with_mean ? "mean " + fmt(s.mean) + ", " : std::string()) + "p50 " + fmt(s.p50) + ", p99 " + fmt(s.p99) +
         ", max " + fmt(s.max) + " ms (n " + std::to_string(s.n) + ")";
}

// --- the sockets -------------------------------------------------------------------

using Ws = websocket::stream<beast::tcp_stream>;

void on_text(Session& s, std::string_view text, Clock::time_point arrival, Clock::time_point warm) {
  json::value v;
  try {
    v = json::parse(text);
  } catch (const std::exception&) {
    ++s.error_frames;
    return;
  }
  const auto& o = v.as_object();
  const auto type = o.at("type").as_string();
  if (type == "state") {
    const auto& cs = o.at("control_seq");
    Sample smp{arrival, o.at("t_s").to_number<double>(), o.at("frame").to_number<long long>(),
               cs.is_null() ? -1 : cs.to_number<long long>()};
    s.samples.push_back(smp);
    while (!s.pending.empty() && s.pending.front().first <= smp.control_seq) {
      if (s.pending.front().second >= warm) s.control_ms.push_back(ms_between(s.pending.front().second, arrival));
      s.pending.pop_front();
    }
  } else if (type == "end") {
    s.end_reason = std::string(o.at("reason").as_string());
  } else {
    ++s.error_frames;
    std::cerr << "session " << s.id << ": " << text << "\n";
  }
}

asio::awaitable<void> reader(Ws& ws, Session& s, Clock::time_point warm) {
  beast::flat_buffer buffer;
  for (;;) {
    auto [ec, n] = co_await ws.async_read(buffer, use_tuple);
    const auto arrival = Clock::now();  // first thing on resumption
    if (ec) {
      if (ec != websocket::error::closed && !s.closing && s.end_reason.empty()) s.failure = "read: " + ec.message();
      co_return;
    }
    const auto data = buffer.cdata();
    on_text(s, std::string_view(static_cast<const char*>(data.data()), data.size()), arrival, warm);
    buffer.consume(n);
  }
}

// Control frames at control_hz, alternating small stick changes, each with the next
// seq; at the end of the flight the close. Each is sent at its slot on an absolute
// schedule (no drift) plus a random fraction of a frame period: at 10 Hz the slots
// alone are a whole number of 60 Hz frames apart, and would always land at the same
// point of the frame clock (just after a frame) and measure one latency only.
asio::awaitable<void> controller(Ws& ws, Session& s, const Options& o, Clock::time_point until) {
  asio::steady_timer timer(co_await asio::this_coro::executor);
  long long seq = 0;
  if (o.control_hz > 0) {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.control_hz));
    std::mt19937_64 random(static_cast<std::uint64_t>(s.id));
    std::uniform_real_distribution<double> phase(0.0, 1.0 / o.frame_hz);
    auto slot = s.opened + period;
    while (slot < until && s.end_reason.empty() && s.failure.empty()) {
      timer.expires_at(slot +
                       std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(phase(random))));
      co_await timer.async_wait(use_tuple);
      if (!s.end_reason.empty()) break;
      ++seq;
      const double lateral = (seq % 2 == 1) ? 0.04 : -0.04;
      const std::string msg = "{\"stick_lateral\":" + fmt(lateral, 2) + ",\"rudder\":" + fmt(lateral / 2, 2) +
                              ",\"seq\":" + std::to_string(seq) + "}";
      s.pending.emplace_back(seq, Clock::now());
      ++s.controls_sent;
      auto [ec, n] = co_await ws.async_write(asio::buffer(msg), use_tuple);
      if (ec) {
        s.failure = "write: " + ec.message();
        co_return;
      }
      slot += period;
    }
  }
  if (s.end_reason.empty() && s.failure.empty() && Clock::now() < until) {
    timer.expires_at(until);
    co_await timer.async_wait(use_tuple);
  }
  if (s.end_reason.empty() && s.failure.empty()) {
    s.closing = true;
    (void)co_await ws.async_close(websocket::close_code::normal, use_tuple);
  }
}

asio::awaitable<void> fly(Session& s, const Options& o, tcp::endpoint at) {
  auto ex = co_await asio::this_coro::executor;
  Ws ws(ex);
  auto& tcp_stream = beast::get_lowest_layer(ws);
  tcp_stream.expires_after(std::chrono::seconds(10));
  if (auto [ec] = co_await tcp_stream.async_connect(at, use_tuple); ec) {
    s.failure = "connect: " + ec.message();
    co_return;
  }
  tcp_stream.socket().set_option(tcp::no_delay(true));
  tcp_stream.expires_never();
  ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
  ws.text(true);
  if (auto [ec] = co_await ws.async_handshake(o.host + ":" + std::to_string(o.port), s.stream, use_tuple); ec) {
    s.failure = "handshake: " + ec.message();
    co_return;
  }
  s.open = true;
  s.opened = Clock::now();
  const auto warm = s.opened + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.warmup_s));
  const auto until = s.opened + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  using namespace asio::experimental::awaitable_operators;
  co_await (reader(ws, s, warm) && controller(ws, s, o, until));
}

// --- HTTP --------------------------------------------------------------------------

void create(client::HttpClient& http, const Options& o, Session& s) {
  const std::string body = json::serialize(json::object{{"trainer_id", o.trainer}, {"frame_hz", o.frame_hz}});
  const auto give_up = Clock::now() + std::chrono::seconds(60);
  for (;;) {
    const auto r = http.post_json("/api/v1/trainer-sessions", body);
    if (r.status == 201) {
      const auto v = json::parse(r.body).as_object();
      s.id = v.at("id").to_number<long long>();
      s.stream = std::string(v.at("stream").as_string());
      return;
    }
    // At most 16 live at once: the sessions of a previous case may still be being kept.
    if (r.status == 429 && Clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      continue;
    }
    throw std::runtime_error("POST /api/v1/trainer-sessions: " + std::to_string(r.status) + " " + r.body);
  }
}

// Waits until the server has kept the session (its state "ended"); its end reason and simulation.
json::object wait_ended(client::HttpClient& http, long long id) {
  const auto give_up = Clock::now() + std::chrono::seconds(30);
  for (;;) {
    const auto r = http.get("/api/v1/trainer-sessions/" + std::to_string(id));
    if (r.status == 200) {
      auto v = json::parse(r.body).as_object();
      // "ended" shows a moment before the end reason does (while it is being stored).
      if ((v.at("state").as_string() == "ended" && v.at("end_reason").is_string()) || Clock::now() > give_up) return v;
    } else if (Clock::now() > give_up) {
      return {{"state", "unknown"}, {"status", r.status}};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// --- the figures ---------------------------------------------------------------------

int run(const Options& o) {
  client::HttpClient http("http://" + o.host + ":" + std::to_string(o.port));
  http.set_bearer_token(o.token);
  std::vector<std::unique_ptr<Session>> sessions;
  for (int i = 0; i < o.sessions; ++i) {
    sessions.push_back(std::make_unique<Session>());
    create(http, o, *sessions.back());
  }

  asio::io_context io(1);
  const tcp::endpoint at(asio::ip::make_address(o.host), o.port);
  for (auto& s : sessions) asio::co_spawn(io, fly(*s, o, at), asio::detached);
  const auto t0 = Clock::now();
  io.run();
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();

  std::map<std::string, int> end_reasons;
  for (auto& s : sessions) {
    const auto v = wait_ended(http, s->id);
    std::string reason = v.contains("end_reason") && v.at("end_reason").is_string()
                             ? std::string(v.at("end_reason").as_string())
                             : std::string(v.at("state").as_string());
    ++end_reasons[reason];
  }

  const double period_ms = 1000.0 / o.frame_hz;
  std::vector<double> period, jitter, server_period, lag, control;
  std::vector<double> session_jitter_p99;
  long long frames = 0, skipped = 0, jumps = 0, repeated = 0, controls_sent = 0, unanswered = 0, errors = 0, failed = 0;
  std::ofstream dump;
  if (!o.dump.empty()) {
    dump.open(o.dump);
    dump << "session,arrival_ms,frame,t_s,control_seq\n";
  }
  for (const auto& s : sessions) {
    if (!s->failure.empty() || !s->open) {
      ++failed;
      std::cerr << "session " << s->id << " failed: " << (s->failure.empty() ? "never opened" : s->failure) << "\n";
    }
    frames += static_cast<long long>(s->samples.size());
    controls_sent += s->controls_sent;
    unanswered += static_cast<long long>(s->pending.size());
    errors += s->error_frames;
    control.insert(control.end(), s->control_ms.begin(), s->control_ms.end());
    const auto warm =
        s->opened + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.warmup_s));
    double min_offset = 1e300;
    for (const auto& x : s->samples)
      min_offset = std::min(min_offset, ms_between(s->opened, x.arrival) - 1000.0 * x.t_s);
    std::vector<double> own_jitter;
    for (std::size_t i = 0; i < s->samples.size(); ++i) {
      const auto& x = s->samples[i];
      if (dump) {
        dump << s->id << "," << fmt(ms_between(t0, x.arrival), 4) << "," << x.frame << "," << fmt(x.t_s, 6) << ","
             << x.control_seq << "\n";
      }
      if (x.arrival < warm) continue;
      lag.push_back(ms_between(s->opened, x.arrival) - 1000.0 * x.t_s - min_offset);
      if (i == 0) continue;
      const auto& prev = s->samples[i - 1];
      if (prev.arrival < warm) continue;
      const double p = ms_between(prev.arrival, x.arrival);
      period.push_back(p);
      jitter.push_back(std::abs(p - period_ms));
      own_jitter.push_back(jitter.back());
      server_period.push_back(1000.0 * (x.t_s - prev.t_s));
      if (x.frame - prev.frame > 1) {
        ++jumps;
        skipped += x.frame - prev.frame - 1;
      }
      if (x.frame == prev.frame) ++repeated;
    }
    session_jitter_p99.push_back(stats(own_jitter).p99);
  }

  const auto sp = stats(period), sj = stats(jitter), ss = stats(server_period), sl = stats(lag), sc = stats(control);
  const double worst_session_p99 =
      session_jitter_p99.empty() ? 0 : *std::max_element(session_jitter_p99.begin(), session_jitter_p99.end());
  const bool jitter_ok = sj.n > 0 && sj.p99 <= 2.0;
  const bool control_ok = sc.n > 0 && sc.p99 <= period_ms + 2.0;
  std::string reasons;
  for (const auto& [r, n] : end_reasons) reasons += (reasons.empty() ? "" : ", ") + r + " " + std::to_string(n);

  std::cout << "trainer sessions" << (o.label.empty() ? "" : " [" + o.label + "]") << ": " << o.sessions << " x "
            << fmt(o.seconds, 0) << " s at " << fmt(o.frame_hz, 0) << " Hz, control frames at " << fmt(o.control_hz, 1)
            << " Hz; warm-up " << fmt(o.warmup_s, 1) << " s left out; wall " << fmt(wall_s, 1) << " s\n"
            << "  frames received       " << frames << " (expected about "
            << static_cast<long long>(o.sessions * o.seconds * o.frame_hz) << ")\n"
            << "  arrival period        " << line(sp) << "\n"
            << "  jitter |period-" << fmt(period_ms, 3) << "|  " << line(sj, false) << "; worst session p99 "
            << fmt(worst_session_p99) << " ms   target p99 <= 2 ms: " << (jitter_ok ? "met" : "NOT met") << "\n"
            << "  server period (t_s)   " << line(ss) << "\n"
            << "  skipped frames        " << skipped << " in " << jumps << " jumps of the frame counter ("
            << fmt(frames > 0 ? 100.0 * static_cast<double>(skipped) / static_cast<double>(frames + skipped) : 0, 2)
            << " % of the frames stepped; conflated or stepped late)\n"
            << "  repeated frames       " << repeated
            << " (the same `frame` as the one before: a tick that stepped nothing, the next one steps two)\n"
            << "  lag over best case    " << line(sl, false) << "\n"
            << "  control -> state      " << line(sc, false) << "   target p99 <= " << fmt(period_ms + 2.0)
            << " ms: " << (control_ok ? "met" : "NOT met") << "\n"
            << "  controls sent " << controls_sent << ", unanswered at the end " << unanswered << ", error frames "
            << errors << ", failed sessions " << failed << ", ended: " << reasons << "\n";

  json::object out{{"label", o.label},
                   {"sessions", o.sessions},
                   {"seconds", o.seconds},
                   {"frame_hz", o.frame_hz},
                   {"control_hz", o.control_hz},
                   {"warmup_s", o.warmup_s},
                   {"frames", frames},
                   {"period_ms", to_json(sp)},
                   {"jitter_ms", to_json(sj, false)},
                   {"worst_session_jitter_p99_ms", worst_session_p99},
                   {"server_period_ms", to_json(ss)},
                   {"skipped_frames", skipped},
                   {"frame_jumps", jumps},
                   {"repeated_frames", repeated},
                   {"lag_ms", to_json(sl, false)},
                   {"control_latency_ms", to_json(sc, false)},
                   {"controls_sent", controls_sent},
                   {"controls_unanswered", unanswered},
                   {"error_frames", errors},
                   {"failed_sessions", failed},
                   {"jitter_target_met", jitter_ok},
                   {"control_target_met", control_ok}};
  json::object ends;
  for (const auto& [r, n] : end_reasons) ends[r] = n;
  out["ended"] = std::move(ends);
  std::cout << "JSON " << json::serialize(out) << std::endl;
  return failed > 0 ? 1 : 0;
}

}  // namespace rotary::bench_trainer_session_load

int main(int argc, char** argv) {
  try {
    return rotary::bench_trainer_session_load::run(rotary::bench_trainer_session_load::parse(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "rotary_trainer_session_load: " << e.what() << "\n";
    return 1;
  }
}

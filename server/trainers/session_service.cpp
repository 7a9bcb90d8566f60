#include "server/trainers/session_service.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "server/json/json_text.hpp"
#include "server/store/simulation_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/trainer_session_repository.hpp"
#include "server/trainers/trainer_card_json.hpp"

namespace rotary::trainers {

using Clock = std::chrono::steady_clock;
using store::TrainerSessionState;

namespace {

// 128 random bits as hex: a ticket lives 30 s and opens one socket.
std::string new_ticket() {
  std::random_device rd;
  static constexpr char digits[] = "0123456789abcdef";
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const auto v = rd();
    for (int k = 0; k < 8; ++k) s += digits[(v >> (4 * k)) & 0xfU];
  }
  return s;
}

// Compared in constant time: timing says nothing about a ticket.
bool same_ticket(std::string_view a, std::string_view b) {
  if (a.size() != b.size() || a.empty()) return false;
  unsigned diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

// The frames must come on time beside the daemon's bulk work (a run's reduction and
// predictions, the store's writer, simulations) on a machine of two cores: the
// stepping thread, which works a few microseconds a frame, asks for a real-time
// priority, else a raised one. Neither needs more than CAP_SYS_NICE or an RTPRIO
// limit (systemd: LimitRTPRIO=10); without them it runs at the normal priority.
void raise_stepping_priority(spdlog::logger& log) {
  pthread_setname_np(pthread_self(), "rotary-stepper");
  sched_param p{};
  p.sched_priority = 10;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0) {
    log.info("trainer sessions: the stepping thread runs at real-time priority (SCHED_FIFO {})", p.sched_priority);
    return;
  }
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), -10) == 0) {
    log.info("trainer sessions: the stepping thread runs at nice -10 (real-time priority not permitted)");
    return;
  }
  log.warn(
      "trainer sessions: the stepping thread runs at normal priority (neither real-time nor a negative nice is "
      "permitted: give rotaryd CAP_SYS_NICE or an RTPRIO limit for steadier frames on a busy machine)");
}

}  // namespace

struct SessionService::Live {
  Live(store::Id i, SessionSetup s, std::unique_ptr<TrainerSession> session, std::string t, Clock::time_point expires)
      : id(i),
        facts{i, s.trainer_id, s.inputs.seed, s.inputs.loading, s.inputs.start},
        aircraft_id(s.aircraft_id),
        card(std::move(s.card)),
        pilot_token(s.pilot.token_id),
        frame_hz(s.inputs.frame_hz),
        core(std::move(session)),
        ticket(std::move(t)),
        ticket_expires(expires) {}

  const store::Id id;
  const SessionFacts facts;
  const std::optional<store::Id> aircraft_id;
  const std::optional<SessionCardItem> card;
  const std::optional<store::Id> pilot_token;
  const double frame_hz;
  std::atomic<bool> ending{false};  // its end is queued: the stepping thread leaves it

  std::mutex m;  // what follows
  std::unique_ptr<TrainerSession> core;
  TrainerSessionState state = TrainerSessionState::waiting;
  std::string ticket;  // empty once used
  Clock::time_point ticket_expires;
  std::vector<std::pair<std::string, Clock::time_point>> watch_tickets;
  Clock::time_point started{};
  std::uint64_t ticks = 0;  // frames due so far: the next at due(ticks + 1)

  // Frame k is due k / frame_hz after the start, rounded to the clock's tick (not k
  // times a rounded period: that drifts from the model's frames, 0.7 ns a frame).
  [[nodiscard]] Clock::time_point due(std::uint64_t k) const {
    return started + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(static_cast<double>(k) / frame_hz));
  }
  [[nodiscard]] std::uint64_t ticks_by(Clock::time_point now) const {
    return static_cast<std::uint64_t>(std::floor(seconds_between(started, now) * frame_hz + 1e-6));
  }
  std::shared_ptr<SessionPeer> pilot;
  std::vector<std::shared_ptr<SessionPeer>> watchers;
};

boost::json::object setup_json(const SessionSetup& s) {
  return {{"trainer_name", s.trainer_name},
          {"pilot", {{"name", s.pilot.name}, {"role", s.pilot.role}}},
          {"seed", s.inputs.seed},
          {"loading", to_json(s.inputs.loading)},
          {"start", to_json(s.inputs.start)},
          {"frame_hz", s.inputs.frame_hz},
          {"card", s.card ? boost::json::value(to_json(*s.card)) : boost::json::value(nullptr)}};
}

SessionService::SessionService(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log,
                               SessionServiceOptions options)
    : store_(store), events_(events), log_(std::move(log)), options_(options) {}

SessionService::~SessionService() { stop(); }

void SessionService::start() {
  const auto stale =
      store_.write([](store::Connection& c) { return store::end_stale_trainer_sessions(c, "shutdown"); });
  if (stale > 0) log_->info("trainer sessions: {} left live by the last run ended as shutdown", stale);
  stepper_ = std::thread([this] { stepping_loop(); });
  keeper_ = std::thread([this] { keeping_loop(); });
}

void SessionService::stop() {
  if (!stepper_.joinable()) return;
  for (const auto id : live_ids()) {
    if (auto s = find(id)) request_end(s, SessionEnd::shutdown);
  }
  {
    std::unique_lock lock(mutex_);
    kept_cv_.wait_for(lock, std::chrono::seconds(10), [&] { return live_.empty(); });
    stopping_ = true;
  }
  step_cv_.notify_all();
  keep_cv_.notify_all();
  stepper_.join();
  keeper_.join();
}

SessionService::Created SessionService::create(SessionSetup setup) {
  {
    std::lock_guard lock(mutex_);
    if (live_.size() + creating_ >= options_.max_live) {
      throw TooManySessions("there are already " + std::to_string(options_.max_live) + " live trainer sessions");
    }
    ++creating_;
  }
  struct Unreserve {
    SessionService& s;
    ~Unreserve() {
      std::lock_guard lock(s.mutex_);
      --s.creating_;
    }
  } unreserve{*this};
  // The session is built before anything is stored: a start it cannot fly throws here.
  const std::string setup_text = json::to_json_text(setup_json(setup));
  const auto trainer_id = setup.trainer_id;
  const auto token = setup.pilot.token_id;
  auto ticket = new_ticket();
  auto session = std::make_unique<TrainerSession>(setup.inputs);
  const store::Id id = store_.write(
      [&](store::Connection& c) { return store::insert_trainer_session(c, trainer_id, setup_text, token); });
  auto live =
      std::make_shared<Live>(id, std::move(setup), std::move(session), ticket, Clock::now() + options_.ticket_ttl);
  {
    std::lock_guard lock(mutex_);
    live_[id] = live;
  }
  publish(id, "waiting");
  return {id, std::move(ticket)};
}

std::shared_ptr<SessionService::Live> SessionService::find(store::Id id) const {
  std::lock_guard lock(mutex_);
  const auto it = live_.find(id);
  return it == live_.end() ? nullptr : it->second;
}

std::vector<store::Id> SessionService::live_ids() const {
  std::lock_guard lock(mutex_);
  std::vector<store::Id> out;
  for (const auto& [id, s] : live_) out.push_back(id);
  return out;
}

std::shared_ptr<SessionPeer> SessionService::open_pilot(store::Id id, std::string_view ticket) {
  auto s = find(id);
  if (!s || s->ending) return nullptr;
  std::lock_guard lock(s->m);
  if (s->state != TrainerSessionState::waiting || Clock::now() > s->ticket_expires || !same_ticket(ticket, s->ticket))
    return nullptr;
  s->ticket.clear();  // one-time
  std::weak_ptr<Live> weak = s;
  SessionPeer::Hooks hooks;
  hooks.open = [this, weak] {
    if (auto l = weak.lock()) begin_flying(l);
  };
  hooks.message = [this, weak](SessionPeer& peer, std::string_view text) {
    if (auto l = weak.lock()) on_control(*l, peer, text);
  };
  hooks.close = [this, weak](SessionPeer&, PeerGone why) {
    if (auto l = weak.lock()) {
      request_end(l, why == PeerGone::closed     ? SessionEnd::closed
                     : why == PeerGone::vanished ? SessionEnd::vanished
                                                 : SessionEnd::shutdown);
    }
  };
  s->pilot = std::make_shared<SessionPeer>(std::move(hooks));
  return s->pilot;
}

std::optional<std::string> SessionService::watch_ticket(store::Id id) {
  auto s = find(id);
  if (!s || s->ending) return std::nullopt;
  std::lock_guard lock(s->m);
  const auto now = Clock::now();
  std::erase_if(s->watch_tickets, [&](const auto& t) { return t.second < now; });
  if (s->watchers.size() + s->watch_tickets.size() >= options_.max_watchers) {
    throw TooManySessions("session " + std::to_string(id) + " has " + std::to_string(options_.max_watchers) +
                          " watchers already");
  }
  auto t = new_ticket();
  s->watch_tickets.emplace_back(t, now + options_.ticket_ttl);
  return t;
}

std::shared_ptr<SessionPeer> SessionService::open_watcher(store::Id id, std::string_view ticket) {
  auto s = find(id);
  if (!s || s->ending) return nullptr;
  {
    std::lock_guard lock(s->m);
    const auto now = Clock::now();
    const auto it = std::find_if(s->watch_tickets.begin(), s->watch_tickets.end(),
                                 [&](const auto& t) { return t.second >= now && same_ticket(ticket, t.first); });
    if (it == s->watch_tickets.end()) return nullptr;
    s->watch_tickets.erase(it);
  }
  return watcher_peer(s);
}

std::shared_ptr<SessionPeer> SessionService::watcher_peer(const std::shared_ptr<Live>& s) {
  std::weak_ptr<Live> weak = s;
  SessionPeer::Hooks hooks;
  hooks.message = [](SessionPeer& peer, std::string_view) {
    peer.reply(R"({"type":"error","field":"","detail":"a watcher's socket is read-only"})");
  };
  // A watcher that leaves is let go; one the server is closing is told so and closed.
  hooks.close = [weak](SessionPeer& peer, PeerGone why) {
    if (why == PeerGone::server_stopping) peer.finish(R"({"type":"end","reason":"shutdown","simulation_id":null})");
    auto l = weak.lock();
    if (!l) return;
    std::lock_guard lock(l->m);
    std::erase_if(l->watchers, [&](const auto& p) { return p.get() == &peer; });
  };
  auto peer = std::make_shared<SessionPeer>(std::move(hooks));
  std::lock_guard lock(s->m);
  s->watchers.push_back(peer);
  return peer;
}

void SessionService::begin_flying(const std::shared_ptr<Live>& s) {
  {
    std::lock_guard lock(s->m);
    if (s->state != TrainerSessionState::waiting) return;
    s->state = TrainerSessionState::flying;
    s->started = Clock::now();
    s->ticks = 0;
    // The first state frame at once: the instruments before the first step.
    s->pilot->offer_state(std::make_shared<const std::string>(json::to_json_text(s->core->state_frame())));
  }
  {
    std::lock_guard lock(mutex_);
    step_wake_ = true;
    keep_jobs_.push_back(
        [this, id = s->id] { store_.write([&](store::Connection& c) { store::set_trainer_session_flying(c, id); }); });
  }
  step_cv_.notify_all();
  keep_cv_.notify_all();
  publish(s->id, "flying");
}

void SessionService::on_control(Live& s, SessionPeer& from, std::string_view text) {
  std::optional<boost::json::object> error;
  {
    std::lock_guard lock(s.m);
    error = s.core->on_control(text);
  }
  if (error) from.reply(json::to_json_text(*error));
}

std::optional<LiveStatus> SessionService::status(store::Id id) const {
  auto s = find(id);
  if (!s) return std::nullopt;
  std::lock_guard lock(s->m);
  return LiveStatus{s->state, s->core->state().t_s, std::string(analysis::trainer_phase_name(s->core->state().phase)),
                    s->core->frozen(), s->watchers.size()};
}

bool SessionService::freeze(store::Id id, bool frozen) {
  auto s = find(id);
  if (!s || s->ending) return false;
  std::lock_guard lock(s->m);
  if (s->state != TrainerSessionState::flying) return false;
  s->core->set_frozen(frozen, seconds_between(s->started, Clock::now()));
  return true;
}

SessionService::ResetOutcome SessionService::reset(store::Id id) {
  auto s = find(id);
  if (!s || s->ending) return ResetOutcome::not_live;
  std::lock_guard lock(s->m);
  if (s->state != TrainerSessionState::flying) return ResetOutcome::not_live;
  return s->core->reset_to_entry() ? ResetOutcome::reset : ResetOutcome::no_entry;
}

SessionService::EndOutcome SessionService::end(store::Id id, SessionEnd why, std::chrono::milliseconds wait) {
  auto s = find(id);
  if (!s) return EndOutcome::not_live;
  request_end(s, why);
  std::unique_lock lock(mutex_);
  return kept_cv_.wait_for(lock, wait, [&] { return !live_.contains(id); }) ? EndOutcome::kept : EndOutcome::ending;
}

// One thread steps every flying session at its own frame rate: it sleeps until the
// earliest frame due, steps what is due, and hands out the state frames. Waiting
// sessions whose ticket expired unused are ended here too.
void SessionService::stepping_loop() {
  if (options_.raise_priority) raise_stepping_priority(*log_);
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    std::vector<std::shared_ptr<Live>> all;
    all.reserve(live_.size());
    for (const auto& [id, s] : live_) all.push_back(s);
    step_wake_ = false;
    lock.unlock();
    const auto now = Clock::now();
    auto next = now + std::chrono::milliseconds(100);
    for (const auto& s : all) next = std::min(next, step(s, now));
    lock.lock();
    step_cv_.wait_until(lock, next, [&] { return stopping_ || step_wake_; });
  }
}

Clock::time_point SessionService::step(const std::shared_ptr<Live>& s, Clock::time_point now) {
  const auto later = now + std::chrono::milliseconds(100);
  if (s->ending) return later;
  SessionEnd ended = SessionEnd::none;
  Clock::time_point due = later;
  {
    std::lock_guard lock(s->m);
    if (s->state == TrainerSessionState::waiting) {
      if (s->ticket_expires < now) ended = SessionEnd::expired;
    } else if (s->state == TrainerSessionState::flying) {
      due = s->due(s->ticks + 1);
      if (due <= now) {
        const auto stepped = s->core->advance_to(seconds_between(s->started, now));
        note_step(seconds_between(due, now), stepped);
        auto frame = std::make_shared<const std::string>(json::to_json_text(s->core->state_frame()));
        s->pilot->offer_state(frame);
        for (const auto& w : s->watchers) w->offer_state(frame);
        // A thread held up past several frames steps them all (the model keeps real
        // time) but sends one frame, and the next is due at the next whole frame.
        s->ticks = s->ticks_by(now);
        due = s->due(s->ticks + 1);
        ended = s->core->ended();
      }
    }
  }
  if (ended != SessionEnd::none) request_end(s, ended);
  return due;
}

void SessionService::note_step(double lateness_s, std::size_t stepped) {
  auto& c = counters_;
  c.frames_sent.fetch_add(1, std::memory_order_relaxed);
  if (lateness_s > 1e-3) c.late_1ms.fetch_add(1, std::memory_order_relaxed);
  if (lateness_s > 2e-3) c.late_2ms.fetch_add(1, std::memory_order_relaxed);
  if (stepped > 1) c.caught_up.fetch_add(1, std::memory_order_relaxed);
  const auto ns = static_cast<std::int64_t>(lateness_s * 1e9);
  if (ns > c.max_lateness_ns.load(std::memory_order_relaxed)) c.max_lateness_ns.store(ns, std::memory_order_relaxed);
}

SteppingStats SessionService::stats() const {
  const auto& c = counters_;
  SteppingStats out;
  out.frames_sent = c.frames_sent.load();
  out.late_1ms = c.late_1ms.load();
  out.late_2ms = c.late_2ms.load();
  out.caught_up = c.caught_up.load();
  out.conflated = c.conflated.load();
  out.max_lateness_s = static_cast<double>(c.max_lateness_ns.load()) * 1e-9;
  std::lock_guard lock(mutex_);
  out.live = live_.size();
  return out;
}

void SessionService::request_end(const std::shared_ptr<Live>& s, SessionEnd why) {
  if (s->ending.exchange(true)) return;
  {
    std::lock_guard lock(mutex_);
    keep_jobs_.push_back([this, s, why] { keep(*s, why); });
  }
  keep_cv_.notify_all();
}

void SessionService::keeping_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    keep_cv_.wait(lock, [&] { return stopping_ || !keep_jobs_.empty(); });
    if (keep_jobs_.empty()) return;  // stopping, and nothing left to keep
    auto job = std::move(keep_jobs_.front());
    keep_jobs_.pop_front();
    lock.unlock();
    try {
      job();
    } catch (const std::exception& e) {
      log_->error("trainer sessions: {}", e.what());
    }
    lock.lock();
  }
}

// The session as a simulation (when it flew), its stored record ended, the end frame
// to its sockets, and it leaves the live sessions.
void SessionService::keep(Live& s, SessionEnd why) {
  std::optional<KeptSession> kept;
  std::string reason;
  {
    std::lock_guard lock(s.m);
    s.core->end(why);
    reason = std::string(session_end_name(s.core->ended()));
    // Whatever goes wrong in keeping it, the session still ends: stored as ended,
    // its sockets told, out of the live sessions.
    try {
      if (s.state == TrainerSessionState::flying) kept = keep_session(*s.core, s.facts, s.card);
    } catch (const std::exception& e) {
      log_->error("trainer session {}: its flight could not be measured and is not kept: {}", s.id, e.what());
    }
  }
  std::optional<store::Id> simulation_id;
  try {
    simulation_id = store_.write([&](store::Connection& c) -> std::optional<store::Id> {
      std::optional<store::Id> sim;
      if (kept) {
        sim = store::insert_simulation(c, s.aircraft_id, kept->request_json, s.pilot_token, s.facts.trainer_id);
        store::finish_simulation(c, *sim, store::SimulationState::completed, kept->metrics_json, kept->rows,
                                 kept->history);
      }
      const auto verdict = kept && kept->verdict ? std::optional(json::to_json_text(*kept->verdict)) : std::nullopt;
      store::end_trainer_session(c, s.id, reason, sim, verdict);
      return sim;
    });
  } catch (const std::exception& e) {
    log_->error("trainer session {}: could not be kept: {}", s.id, e.what());
  }
  if (simulation_id) {
    events_.publish("simulation", json::to_json_text(boost::json::object{{"id", *simulation_id},
                                                                         {"state", "completed"},
                                                                         {"kind", "trainer"},
                                                                         {"rows", kept->rows},
                                                                         {"session_id", s.id}}));
  }
  const std::string last = json::to_json_text(
      boost::json::object{{"type", "end"}, {"reason", reason}, {"simulation_id", json::or_null(simulation_id)}});
  {
    // Ended only now: until its record says how, the session shows as it was.
    std::lock_guard lock(s.m);
    s.state = TrainerSessionState::ended;
    if (s.pilot) {
      s.pilot->finish(last);
      counters_.conflated.fetch_add(s.pilot->conflated());
    }
    for (const auto& w : s.watchers) w->finish(last);
  }
  {
    std::lock_guard lock(mutex_);
    live_.erase(s.id);
  }
  kept_cv_.notify_all();
  publish(s.id, "ended", {{"end_reason", reason}, {"simulation_id", json::or_null(simulation_id)}});
  log_->info("trainer session {} ended ({}){}", s.id, reason,
             simulation_id ? ", kept as simulation " + std::to_string(*simulation_id) : std::string());
}

void SessionService::publish(store::Id id, std::string_view state, const boost::json::object& extra) {
  boost::json::object o{{"id", id}, {"state", state}};
  for (const auto& kv : extra) o[kv.key()] = kv.value();
  events_.publish("trainer_session", json::to_json_text(o));
}

}  // namespace rotary::trainers

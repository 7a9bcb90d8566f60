#pragma once
// Real-time trainer sessions (issue 17, docs/TRAINER_SESSIONS.md): the sessions live
// in this daemon, each a TrainerSession (sans-IO) stepped by one stepping thread at
// its frame rate on the steady clock, its state frames handed to its sockets'
// mailboxes (SessionPeer: conflated), its pilot's control frames applied from the
// next frame. One-time tickets open the sockets (a browser cannot send a bearer
// token on a WebSocket). A session that ends is kept by a second thread, so that
// the stepping thread never waits on the database: as a simulation (history,
// metrics, the controls as knots) with the card item's verdict.
#include <spdlog/fwd.h>

#include <boost/json/object.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/events/event_hub.hpp"
#include "server/store/records.hpp"
#include "server/store/store_fwd.hpp"
#include "server/store/trainer_session_repository.hpp"
#include "server/trainers/session_peer.hpp"
#include "server/trainers/session_record.hpp"
#include "server/trainers/trainer_session.hpp"

namespace rotary::trainers {

struct SessionServiceOptions {
  std::size_t max_live = 16;                     // sessions waiting or flying at once
  std::chrono::milliseconds ticket_ttl{30'000};  // a ticket opens its socket within this
  std::size_t max_watchers = 8;                  // per session
  bool raise_priority = true;                    // the stepping thread asks for a real-time priority
};

class TooManySessions : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SessionPilot {
  std::optional<store::Id> token_id;
  std::string name;
  std::string role;
};

// What a session is set up with (read from the request by the route).
struct SessionSetup {
  store::Id trainer_id = 0;
  std::optional<store::Id> aircraft_id;  // the trainer's, if it has one
  std::string trainer_name;
  TrainerSessionInputs inputs;
  std::optional<SessionCardItem> card;
  SessionPilot pilot;
};

// A live session as the instructor sees it.
struct LiveStatus {
  store::TrainerSessionState state = store::TrainerSessionState::waiting;
  double t_s = 0.0;
  std::string phase;
  bool frozen = false;
  std::size_t watchers = 0;
};

// The stepping thread's own account (for /metrics): how late frames were stepped
// after they fell due, and what the clients missed.
struct SteppingStats {
  std::size_t live = 0;           // sessions waiting or flying
  std::uint64_t frames_sent = 0;  // state frames handed to the pilots' sockets
  std::uint64_t late_1ms = 0;     // of them, stepped over 1 ms after due
  std::uint64_t late_2ms = 0;     // … over 2 ms
  std::uint64_t caught_up = 0;    // ticks that had to step more than one frame
  std::uint64_t conflated = 0;    // state frames replaced before a client took them (ended sessions)
  double max_lateness_s = 0.0;
};

// The setup as stored and shown: {trainer_name, pilot, seed, loading, start, frame_hz, card}.
boost::json::object setup_json(const SessionSetup& s);

class SessionService {
 public:
  SessionService(store::Store& store, events::EventHub& events, std::shared_ptr<spdlog::logger> log,
                 SessionServiceOptions options = {});
  SessionService(const SessionService&) = delete;
  SessionService& operator=(const SessionService&) = delete;
  ~SessionService();

  // Ends what a stopped daemon left live (as "shutdown"), then starts the threads.
  void start();
  // Ends every live session ("shutdown"), keeps them, and stops the threads.
  void stop();

  struct Created {
    store::Id id = 0;
    std::string ticket;
  };
  // Stored, waiting for its pilot's socket. Throws TooManySessions; std::invalid_argument
  // for a start the model cannot fly.
  Created create(SessionSetup setup);

  // The ticket is checked and used up: the pilot's socket, or none (a wrong, expired
  // or used ticket, a session not waiting).
  std::shared_ptr<SessionPeer> open_pilot(store::Id id, std::string_view ticket);
  // A one-time ticket for a read-only socket; none when the session is not live.
  std::optional<std::string> watch_ticket(store::Id id);
  std::shared_ptr<SessionPeer> open_watcher(store::Id id, std::string_view ticket);

  [[nodiscard]] std::optional<LiveStatus> status(store::Id id) const;
  [[nodiscard]] SteppingStats stats() const;
  [[nodiscard]] std::vector<store::Id> live_ids() const;
  // False: not live here.
  bool freeze(store::Id id, bool frozen);
  enum class ResetOutcome { reset, no_entry, not_live };
  ResetOutcome reset(store::Id id);
  // Ends the session and waits until it is kept (or `wait` passes: ending).
  enum class EndOutcome { kept, ending, not_live };
  EndOutcome end(store::Id id, SessionEnd why, std::chrono::milliseconds wait = std::chrono::milliseconds(10'000));

 private:
  struct Live;
  void stepping_loop();
  void keeping_loop();
  // Steps a flying session's due frames and hands its state frame out; the next
  // time it is due.
  std::chrono::steady_clock::time_point step(const std::shared_ptr<Live>& s, std::chrono::steady_clock::time_point now);
  void request_end(const std::shared_ptr<Live>& s, SessionEnd why);
  void note_step(double lateness_s, std::size_t stepped);
  void keep(Live& s, SessionEnd why);
  void begin_flying(const std::shared_ptr<Live>& s);
  void on_control(Live& s, SessionPeer& from, std::string_view text);
  std::shared_ptr<SessionPeer> watcher_peer(const std::shared_ptr<Live>& s);
  std::shared_ptr<Live> find(store::Id id) const;
  void publish(store::Id id, std::string_view state, const boost::json::object& extra = {});

  store::Store& store_;
  events::EventHub& events_;
  std::shared_ptr<spdlog::logger> log_;
  SessionServiceOptions options_;

  mutable std::mutex mutex_;  // live_, stopping_, the keeping queue
  std::map<store::Id, std::shared_ptr<Live>> live_;
  std::condition_variable step_cv_;  // a session began flying, or stop
  std::condition_variable keep_cv_;  // an end or a store job to do, or stop
  std::condition_variable kept_cv_;  // a session was kept
  std::deque<std::function<void()>> keep_jobs_;
  // The stepping thread's counters: atomics, so that it takes no lock to count (a
  // lock a normal-priority thread holds while preempted would delay its frames).
  struct Counters {
    std::atomic<std::uint64_t> frames_sent{0}, late_1ms{0}, late_2ms{0}, caught_up{0}, conflated{0};
    std::atomic<std::int64_t> max_lateness_ns{0};
  } counters_;
  bool stopping_ = false;
  bool step_wake_ = false;    // a session began flying: the stepping thread plans again
  std::size_t creating_ = 0;  // sessions being created, counted against max_live
  std::thread stepper_;
  std::thread keeper_;
};

}  // namespace rotary::trainers

#pragma once
// Fan-out of daemon events (run state changes, reduced points) to live subscribers.
// Each subscriber has a bounded queue: one that does not keep up is dropped, so a slow
// client never holds events in memory without bound or slows down the publisher.
// Recent events are kept for a while, so that a client reconnecting with the id of
// the last event it saw gets what it missed.
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace rotary::events {

struct Event {
  std::uint64_t id = 0;  // increasing from 1
  std::string type;      // "run", "point", ...
  std::string data;      // one JSON object, on one line
};

class EventHub;

class Subscription {
 public:
  // Moves the queued events into `out`. False once the subscription has ended (the
  // hub dropped it for falling behind, or it was closed); `out` still gets the rest.
  bool take(std::vector<Event>& out);
  // Called from the publisher's thread whenever events arrive or the subscription
  // ends; must not block. Replaces any earlier waker.
  void on_ready(std::function<void()> waker);
  void close();
  [[nodiscard]] bool dropped() const;

 private:
  friend class EventHub;
  explicit Subscription(std::size_t max_queue) : max_queue_(max_queue) {}
  void push(const Event& e);  // hub's mutex held

  mutable std::mutex mutex_;
  std::deque<Event> queue_;
  std::size_t max_queue_;
  bool ended_ = false;
  bool dropped_ = false;
  std::function<void()> waker_;
};

class EventHub {
 public:
  explicit EventHub(std::size_t history = 512) : history_limit_(history) {}

  // A new subscriber; with `last_seen`, the kept events after it are queued first.
  std::shared_ptr<Subscription> subscribe(std::size_t max_queue, std::optional<std::uint64_t> last_seen = {});
  void publish(std::string type, std::string data);
  // Ends every subscription (daemon shutdown).
  void close_all();

  [[nodiscard]] std::size_t subscribers() const;
  [[nodiscard]] std::uint64_t published() const;
  [[nodiscard]] std::uint64_t dropped() const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::weak_ptr<Subscription>> subscribers_;
  std::deque<Event> history_;
  std::size_t history_limit_;
  std::uint64_t next_id_ = 1;
  std::uint64_t dropped_ = 0;
};

}  // namespace rotary::events

#pragma once
// Fan-out of daemon events (run state changes, reduced points) to live subscribers.
// Each subscriber has a bounded queue: one that does not keep up is dropped, so a slow
// client never holds events in memory without bound or slows down the publisher.
// Recent events are kept for a while, so that a client reconnecting with the id of
// the last event it saw gets what it missed.
// An event may carry a detailed form besides its compact one (a prediction with the
// curves behind its figures, ~50 kB for the GTM): it goes only to subscribers that asked for
// that type's detail, is shared between them rather than copied, and is not kept
// for replay, where 50 kB times the kept events would be too much memory. A
// subscriber behind on its queue keeps only the newest detailed event of each thing
// (a market-data feed's conflation), so a slow link receives fewer curves, not
// stale ones, and a client never re-fetches what a queued newer event brings.
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace rotary::events {

struct Event {
  std::uint64_t id = 0;  // increasing from 1
  std::string type;      // "run", "point", ...
  std::string data;      // one JSON object, on one line
  // The detailed form, one JSON object on one line, for subscribers that asked for
  // it; null when there is none (or it was not asked for).
  std::shared_ptr<const std::string> detail;
  // What the detail is the latest state of ("prediction 3 1": a dataset's prediction
  // for a mass case): a detailed event still queued when a newer one with the same
  // key comes is dropped, since it says nothing the newer does not. Empty: none is.
  std::string detail_key;

  [[nodiscard]] const std::string& text() const { return detail ? *detail : data; }
};

// What a subscriber wants besides the compact events.
struct SubscriptionOptions {
  std::size_t max_queue = 1024;               // events behind before it is dropped
  std::size_t max_queue_bytes = 16U << 20U;   // or this many bytes of queued event text
  std::set<std::string, std::less<>> detail;  // event types to get in detailed form
  // The credential (API token id) the stream was opened with: revoking it ends the
  // stream at once (close_owned_by), not only the next request made with it.
  std::optional<std::int64_t> owner;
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
  explicit Subscription(SubscriptionOptions options) : options_(std::move(options)) {}
  void push(const Event& e);               // hub's mutex held
  void supersede(const std::string& key);  // drops the queued detail of `key`, if any; mutex_ held

  mutable std::mutex mutex_;
  std::deque<Event> queue_;
  std::size_t queued_bytes_ = 0;
  const SubscriptionOptions options_;
  bool ended_ = false;
  bool dropped_ = false;
  std::function<void()> waker_;
};

class EventHub {
 public:
  explicit EventHub(std::size_t history = 512) : history_limit_(history) {}

  // A new subscriber; with `last_seen`, the kept events after it are queued first.
  std::shared_ptr<Subscription> subscribe(SubscriptionOptions options, std::optional<std::uint64_t> last_seen = {});
  std::shared_ptr<Subscription> subscribe(std::size_t max_queue, std::optional<std::uint64_t> last_seen = {});
  void publish(std::string type, std::string data, std::shared_ptr<const std::string> detail = nullptr,
               std::string detail_key = {});
  // Whether a subscriber now wants `type` in detail: a publisher can skip building
  // a detailed form nobody reads.
  [[nodiscard]] bool wants_detail(std::string_view type) const;
  // Ends every subscription (daemon shutdown).
  void close_all();
  // Ends the subscriptions opened with this credential; returns how many.
  std::size_t close_owned_by(std::int64_t owner);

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

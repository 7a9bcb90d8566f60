#include "server/events/event_hub.hpp"

#include <algorithm>

namespace rotary::events {

bool Subscription::take(std::vector<Event>& out) {
  std::lock_guard lock(mutex_);
  for (auto& e : queue_) out.push_back(std::move(e));
  queue_.clear();
  queued_bytes_ = 0;
  return !ended_;
}

void Subscription::on_ready(std::function<void()> waker) {
  bool ready = false;
  {
    std::lock_guard lock(mutex_);
    waker_ = std::move(waker);
    ready = !queue_.empty() || ended_;
  }
  if (ready && waker_) waker_();
}

void Subscription::close() {
  std::function<void()> w;
  {
    std::lock_guard lock(mutex_);
    ended_ = true;
    w = waker_;
  }
  if (w) w();
}

bool Subscription::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

void Subscription::push(const Event& e) {
  std::function<void()> w;
  {
    std::lock_guard lock(mutex_);
    if (ended_) return;
    const bool detailed = e.detail && options_.detail.contains(e.type);
    if (detailed && !e.detail_key.empty()) supersede(e.detail_key);
    const std::size_t bytes = detailed ? e.detail->size() : e.data.size();
    // The byte cap counts only with events queued before: one event larger than the
    // cap on its own is sent, not a reason to drop a client that keeps up.
    if (queue_.size() >= options_.max_queue || (!queue_.empty() && queued_bytes_ + bytes > options_.max_queue_bytes)) {
      // Falling behind: the client gets what is queued, then the stream ends; it
      // can reconnect with Last-Event-ID.
      ended_ = true;
      dropped_ = true;
    } else {
      queue_.push_back(detailed ? e : Event{e.id, e.type, e.data, nullptr, {}});
      queued_bytes_ += bytes;
    }
    w = waker_;
  }
  if (w) w();
}

void Subscription::supersede(const std::string& key) {
  // Only the one queued detail of this key can be there: each push leaves one.
  for (auto it = queue_.begin(); it != queue_.end(); ++it) {
    if (!it->detail || it->detail_key != key) continue;
    queued_bytes_ -= it->detail->size();
    queue_.erase(it);
    return;
  }
}

std::shared_ptr<Subscription> EventHub::subscribe(std::size_t max_queue, std::optional<std::uint64_t> last_seen) {
  SubscriptionOptions options;
  options.max_queue = max_queue;
  return subscribe(std::move(options), last_seen);
}

std::shared_ptr<Subscription> EventHub::subscribe(SubscriptionOptions options, std::optional<std::uint64_t> last_seen) {
  options.max_queue = std::max<std::size_t>(options.max_queue, 1);
  std::shared_ptr<Subscription> s(new Subscription(std::move(options)));
  std::lock_guard lock(mutex_);
  if (last_seen) {
    for (const auto& e : history_) {
      if (e.id > *last_seen) s->push(e);
    }
  }
  subscribers_.push_back(s);
  return s;
}

void EventHub::publish(std::string type, std::string data, std::shared_ptr<const std::string> detail,
                       std::string detail_key) {
  std::lock_guard lock(mutex_);
  Event e{next_id_++, std::move(type), std::move(data), std::move(detail), std::move(detail_key)};
  std::erase_if(subscribers_, [&](const std::weak_ptr<Subscription>& w) {
    auto s = w.lock();
    if (!s) return true;
    s->push(e);
    if (s->dropped()) {
      ++dropped_;
      return true;
    }
    return false;
  });
  e.detail.reset();  // replayed compact only
  e.detail_key.clear();
  history_.push_back(std::move(e));
  if (history_.size() > history_limit_) history_.pop_front();
}

bool EventHub::wants_detail(std::string_view type) const {
  std::lock_guard lock(mutex_);
  return std::any_of(subscribers_.begin(), subscribers_.end(), [&](const std::weak_ptr<Subscription>& w) {
    const auto s = w.lock();
    return s && s->options_.detail.contains(type);
  });
}

void EventHub::close_all() {
  std::vector<std::shared_ptr<Subscription>> live;
  {
    std::lock_guard lock(mutex_);
    for (auto& w : subscribers_) {
      if (auto s = w.lock()) live.push_back(std::move(s));
    }
    subscribers_.clear();
  }
  for (auto& s : live) s->close();
}

std::size_t EventHub::close_owned_by(std::int64_t owner) {
  std::vector<std::shared_ptr<Subscription>> owned;
  {
    std::lock_guard lock(mutex_);
    std::erase_if(subscribers_, [&](const std::weak_ptr<Subscription>& w) {
      auto s = w.lock();
      if (!s) return true;
      if (s->options_.owner != owner) return false;
      owned.push_back(std::move(s));
      return true;
    });
  }
  for (auto& s : owned) s->close();
  return owned.size();
}

std::size_t EventHub::subscribers() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(
      std::count_if(subscribers_.begin(), subscribers_.end(), [](const auto& w) { return !w.expired(); }));
}

std::uint64_t EventHub::published() const {
  std::lock_guard lock(mutex_);
  return next_id_ - 1;
}

std::uint64_t EventHub::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace rotary::events

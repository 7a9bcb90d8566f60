#include "server/events/event_hub.hpp"

#include <algorithm>

namespace rotary::events {

bool Subscription::take(std::vector<Event>& out) {
  std::lock_guard lock(mutex_);
  for (auto& e : queue_) out.push_back(std::move(e));
  queue_.clear();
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
    if (queue_.size() >= max_queue_) {
      // Falling behind: the client gets what is queued, then the stream ends; it
      // can reconnect with Last-Event-ID.
      ended_ = true;
      dropped_ = true;
    } else {
      queue_.push_back(e);
    }
    w = waker_;
  }
  if (w) w();
}

std::shared_ptr<Subscription> EventHub::subscribe(std::size_t max_queue, std::optional<std::uint64_t> last_seen) {
  std::shared_ptr<Subscription> s(new Subscription(std::max<std::size_t>(max_queue, 1)));
  std::lock_guard lock(mutex_);
  if (last_seen) {
    for (const auto& e : history_) {
      if (e.id > *last_seen) s->push(e);
    }
  }
  subscribers_.push_back(s);
  return s;
}

void EventHub::publish(std::string type, std::string data) {
  std::lock_guard lock(mutex_);
  Event e{next_id_++, std::move(type), std::move(data)};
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
  history_.push_back(std::move(e));
  if (history_.size() > history_limit_) history_.pop_front();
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

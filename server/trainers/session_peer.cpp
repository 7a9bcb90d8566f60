#include "server/trainers/session_peer.hpp"

namespace rotary::trainers {

void SessionPeer::offer_state(std::shared_ptr<const std::string> frame) {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    if (state_) ++conflated_;
    state_ = std::move(frame);
  }
  wake();
}

void SessionPeer::reply(std::string message) {
  {
    std::lock_guard lock(mutex_);
    if (finished_ || replies_.size() >= max_replies) return;
    replies_.push_back(std::move(message));
  }
  wake();
}

void SessionPeer::finish(std::string last_message) {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
    last_ = std::move(last_message);
  }
  wake();
}

bool SessionPeer::finished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

std::size_t SessionPeer::conflated() const {
  std::lock_guard lock(mutex_);
  return conflated_;
}

void SessionPeer::on_open() {
  if (hooks_.open) hooks_.open();
}

void SessionPeer::on_message(std::string_view text) {
  if (hooks_.message) hooks_.message(*this, text);
}

bool SessionPeer::next(std::vector<std::string>& out) {
  std::lock_guard lock(mutex_);
  for (auto& r : replies_) out.push_back(std::move(r));
  replies_.clear();
  if (state_) {
    out.push_back(*state_);
    state_.reset();
  }
  if (!finished_) return true;
  if (last_) {
    out.push_back(std::move(*last_));
    last_.reset();
  }
  return false;
}

void SessionPeer::on_ready(std::function<void()> waker) {
  std::lock_guard lock(mutex_);
  waker_ = std::move(waker);
}

void SessionPeer::on_close(PeerGone why) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    closed_ = true;
  }
  if (hooks_.close) hooks_.close(*this, why);
}

// The waker only posts to the socket's strand: called outside the lock.
void SessionPeer::wake() {
  std::function<void()> w;
  {
    std::lock_guard lock(mutex_);
    w = waker_;
  }
  if (w) w();
}

}  // namespace rotary::trainers

#pragma once
// One WebSocket of a trainer session, at the server's end: the pilot's or a
// watcher's. A mailbox that conflates: the newest state frame replaces one not yet
// sent (a slow client gets the newest, never a queue), answers wait in a short
// queue, and the end frame comes last before the socket closes. The API adapts it
// to the network's api::SocketPeer (handlers_trainer_sessions.cpp), as it does an
// event subscription to an event stream.
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rotary::trainers {

// How a socket ended: its client closed it, stopped answering, or the server is stopping.
enum class PeerGone { closed, vanished, server_stopping };

class SessionPeer {
 public:
  struct Hooks {
    std::function<void()> open;
    std::function<void(SessionPeer&, std::string_view)> message;  // the peer, to answer on
    std::function<void(SessionPeer&, PeerGone)> close;
  };
  static constexpr std::size_t max_replies = 16;  // more waiting are dropped

  explicit SessionPeer(Hooks hooks) : hooks_(std::move(hooks)) {}

  // From the stepping thread: the frame to send next, replacing one not yet sent.
  void offer_state(std::shared_ptr<const std::string> frame);
  // An answer to the client (an error frame).
  void reply(std::string message);
  // The last message; then the socket closes. Later offers are ignored.
  void finish(std::string last_message);
  [[nodiscard]] bool finished() const;
  // State frames replaced before they were sent (a slow client).
  [[nodiscard]] std::size_t conflated() const;

  // The socket's side (api::SocketPeer's calls).
  void on_open();
  void on_message(std::string_view text);
  bool next(std::vector<std::string>& out);  // false once finished, after the last message
  void on_ready(std::function<void()> waker);
  void on_close(PeerGone why);  // once; later calls do nothing

 private:
  void wake();

  Hooks hooks_;
  mutable std::mutex mutex_;
  std::shared_ptr<const std::string> state_;
  std::deque<std::string> replies_;
  std::optional<std::string> last_;
  bool finished_ = false;
  bool closed_ = false;
  std::size_t conflated_ = 0;
  std::function<void()> waker_;
};

}  // namespace rotary::trainers

#pragma once
// rotary-rig-sim's side of the stream protocol over TCP: hello, the proof of the
// rig's secret over the welcome's nonce, then points sent while a reader thread
// takes the daemon's acknowledgements; at most `window` points may wait for theirs.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "acquisition/protocol.hpp"

namespace rotary::rigsim {

// The daemon refused the stream (an error frame) or a point (a rejected ack).
class Refused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// The connection was lost: the caller may reconnect and send again.
class Lost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RigLink {
 public:
  RigLink(const std::string& host, std::uint16_t port, const std::string& rig_id, const std::string& secret,
          std::size_t window);
  RigLink(const RigLink&) = delete;
  RigLink& operator=(const RigLink&) = delete;
  ~RigLink();

  [[nodiscard]] const std::string& server() const { return server_; }
  // Sends bytes; when `ends_point` blocks first until fewer than `window` points
  // await their acknowledgement.
  void send(std::span<const std::uint8_t> bytes, bool ends_point);
  // Waits for every acknowledgement; returns how many points were stored new.
  std::uint32_t drain();
  [[nodiscard]] std::uint32_t acknowledged() const;
  // When each point's acknowledgement arrived (steady clock, ns since its epoch:
  // CLOCK_MONOTONIC, which other processes on the machine share), in arrival order.
  struct AckTime {
    std::uint32_t point = 0;
    std::int64_t steady_ns = 0;
  };
  [[nodiscard]] std::vector<AckTime> ack_times() const;

 private:
  void read_loop();
  void check() const;  // rethrows what the reader saw

  struct Socket;
  std::unique_ptr<Socket> socket_;
  std::string server_;
  std::size_t window_;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t outstanding_ = 0;
  std::uint32_t acknowledged_ = 0;
  std::uint32_t stored_ = 0;
  std::vector<AckTime> ack_times_;
  std::string refused_;
  std::string lost_;
  bool closing_ = false;
};

}  // namespace rotary::rigsim

#pragma once
// A real io runtime on loopback for the socket front ends, and a blocking client
// that speaks to them byte by byte (plain Asio, so that a test can send half a
// request or nothing at all).
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>

#include <chrono>
#include <future>
#include <string>
#include <thread>

#include "server/net/io_runtime.hpp"

namespace rotary::test {

class IoThread {
 public:
  IoThread() : io_(2), thread_([this] { io_.run(); }) {}
  IoThread(const IoThread&) = delete;
  IoThread& operator=(const IoThread&) = delete;
  ~IoThread() {
    io_.stop();
    thread_.join();
  }
  net::IoRuntime& io() { return io_; }

 private:
  net::IoRuntime io_;
  std::thread thread_;
};

inline std::shared_ptr<spdlog::logger> null_logger() {
  return std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

// A client socket with a receive timeout, so that a test that waits for an answer
// that never comes fails instead of hanging.
class Client {
 public:
  explicit Client(std::uint16_t port) : socket_(io_) {
    socket_.connect({boost::asio::ip::make_address("127.0.0.1"), port});
    const timeval tv{10, 0};
    setsockopt(socket_.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  void send(const std::string& bytes) { boost::asio::write(socket_, boost::asio::buffer(bytes)); }
  void send(const std::vector<std::uint8_t>& bytes) { boost::asio::write(socket_, boost::asio::buffer(bytes)); }
  // Reads until `needle` has arrived (true) or the server closed the connection.
  bool read_until(const std::string& needle) {
    while (received_.find(needle) == std::string::npos) {
      if (!read_some()) return false;
    }
    return true;
  }
  // Reads until `n` bytes have arrived in all (true) or the server closed the connection.
  bool read_at_least(std::size_t n) {
    while (received_.size() < n) {
      if (!read_some()) return false;
    }
    return true;
  }
  // True when the server has closed the connection (everything it sent is kept).
  bool closed_by_server() {
    while (read_some()) {
    }
    return eof_;
  }
  [[nodiscard]] const std::string& received() const { return received_; }
  void clear() { received_.clear(); }

 private:
  bool read_some() {
    char buf[4096];
    boost::system::error_code ec;
    const auto n = socket_.read_some(boost::asio::buffer(buf), ec);
    if (ec) {
      eof_ = ec == boost::asio::error::eof || ec == boost::asio::error::connection_reset;
      return false;
    }
    received_.append(buf, n);
    return true;
  }
  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_;
  std::string received_;
  bool eof_ = false;
};

// A shutdown's completion, awaited with a bound.
struct Done {
  std::promise<bool> promise;
  std::future<bool> future = promise.get_future();
  std::function<void(bool)> callback() {
    return [this](bool clean) { promise.set_value(clean); };
  }
  std::optional<bool> wait(std::chrono::seconds bound = std::chrono::seconds(20)) {
    if (future.wait_for(bound) != std::future_status::ready) return std::nullopt;
    return future.get();
  }
};

}  // namespace rotary::test

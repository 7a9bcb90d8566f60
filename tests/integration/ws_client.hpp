#pragma once
// A small blocking WebSocket client for the integration tests (trainer sessions):
// Beast's websocket stream on its own io_context, each operation run to completion
// or to a deadline. Pings from the server are answered while a read is running
// (Beast does it), so a client that stops calling read() stops answering them.
#include <netinet/in.h>
#include <sys/socket.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/field.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rotary::test {

class WsClient {
 public:
  using Clock = std::chrono::steady_clock;

  // rcvbuf_bytes: the socket's receive buffer set before it connects (the kernel's
  // own queue of what the client has not read yet), or the system's default.
  explicit WsClient(std::uint16_t port, std::optional<int> rcvbuf_bytes = std::nullopt) : port_(port), ws_(ioc_) {
    auto& sock = boost::beast::get_lowest_layer(ws_).socket();
    sock.open(boost::asio::ip::tcp::v4());
    if (rcvbuf_bytes) sock.set_option(boost::asio::socket_base::receive_buffer_size(*rcvbuf_bytes));
    sock.connect({boost::asio::ip::make_address("127.0.0.1"), port_});
  }
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  // The upgrade: the status of the server's answer (101 once upgraded), −1 when it
  // gave none; the body of an answer that refused it in `body`.
  int open(const std::string& target, std::string* body = nullptr) {
    boost::beast::websocket::response_type res;
    boost::system::error_code ec;
    ws_.set_option(boost::beast::websocket::stream_base::decorator([](boost::beast::websocket::request_type& req) {
      req.set(boost::beast::http::field::user_agent, "rotary-it");
    }));
    ws_.read_message_max(1 << 20);
    ws_.handshake(res, "127.0.0.1:" + std::to_string(port_), target, ec);
    if (body != nullptr) *body = res.body();
    open_ = !ec;
    if (!ec) return static_cast<int>(res.result_int());  // 101
    // Refused: the server's answer; or no answer at all (the connection closed).
    return ec == boost::beast::websocket::error::upgrade_declined ? static_cast<int>(res.result_int()) : -1;
  }

  // The next text message, or none when `timeout` passes first or the socket closed
  // (closed() tells which).
  std::optional<std::string> read(std::chrono::milliseconds timeout) {
    if (!open_) return std::nullopt;
    boost::beast::flat_buffer buffer;
    bool done = false;
    boost::system::error_code ec;
    ws_.async_read(buffer, [&](boost::system::error_code e, std::size_t) {
      ec = e;
      done = true;
    });
    run_until(done, timeout);
    if (!done) {
      // The deadline: the read is cancelled and the stream is no longer usable.
      boost::system::error_code ignored;
      boost::beast::get_lowest_layer(ws_).socket().cancel(ignored);
      run_until(done, std::chrono::seconds(5));
      open_ = false;
      timed_out_ = true;
      return std::nullopt;
    }
    if (ec) {
      open_ = false;
      closed_ = true;
      error_ = ec;
      return std::nullopt;
    }
    return boost::beast::buffers_to_string(buffer.data());
  }

  bool send(std::string_view text) {
    if (!open_) return false;
    bool done = false;
    boost::system::error_code ec;
    ws_.text(true);
    ws_.async_write(boost::asio::buffer(text.data(), text.size()), [&](boost::system::error_code e, std::size_t) {
      ec = e;
      done = true;
    });
    run_until(done, std::chrono::seconds(5));
    if (!done || ec) {
      open_ = false;
      return false;
    }
    return true;
  }

  // A close frame, then until the server's close frame (or the deadline).
  void close(boost::beast::websocket::close_code code = boost::beast::websocket::close_code::normal) {
    if (!open_) return;
    bool done = false;
    ws_.async_close(code, [&](boost::system::error_code) { done = true; });
    run_until(done, std::chrono::seconds(5));
    open_ = false;
    closed_ = true;
  }

  // The TCP connection dropped at once, no close frame.
  void drop() {
    boost::system::error_code ignored;
    boost::beast::get_lowest_layer(ws_).socket().close(ignored);
    open_ = false;
  }

  [[nodiscard]] bool is_open() const { return open_; }
  [[nodiscard]] bool closed() const { return closed_; }
  [[nodiscard]] bool timed_out() const { return timed_out_; }
  [[nodiscard]] boost::system::error_code error() const { return error_; }
  // The server's close frame (after a read ended with closed()).
  [[nodiscard]] boost::beast::websocket::close_reason close_reason() const { return ws_.reason(); }

 private:
  void run_until(const bool& done, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    ioc_.restart();
    while (!done && Clock::now() < deadline) {
      ioc_.run_one_until(deadline);
      if (ioc_.stopped()) ioc_.restart();
    }
  }

  std::uint16_t port_;
  boost::asio::io_context ioc_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  bool open_ = false;
  bool closed_ = false;
  bool timed_out_ = false;
  boost::system::error_code error_;
};

}  // namespace rotary::test

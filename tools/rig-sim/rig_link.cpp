#include "tools/rig-sim/rig_link.hpp"

#include <chrono>

#include "acquisition/rig_auth.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>

namespace rotary::rigsim {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using namespace acquisition;

struct RigLink::Socket {
  asio::io_context io;
  tcp::socket socket{io};
};

RigLink::RigLink(const std::string& host, std::uint16_t port, const std::string& rig_id, const std::string& secret,
                 std::size_t window)
    : socket_(std::make_unique<Socket>()), window_(std::max<std::size_t>(window, 1)) {
  try {
    tcp::resolver resolver(socket_->io);
    asio::connect(socket_->socket, resolver.resolve(host, std::to_string(port)));
    socket_->socket.set_option(tcp::no_delay(true));
    const auto hello = encode(Hello{rig_id, "rotary-rig-sim"});
    asio::write(socket_->socket, asio::buffer(hello));
    // The welcome, before anything else.
    Decoder d;
    std::vector<std::uint8_t> buf(4096);
    for (;;) {
      const auto n = socket_->socket.read_some(asio::buffer(buf));
      d.feed(std::span(buf.data(), n));
      if (auto f = d.next()) {
        if (const auto* w = std::get_if<Welcome>(&*f)) {
          server_ = w->server;
          // The proof, before anything else; a refusal of it comes back as an error frame.
          asio::write(socket_->socket, asio::buffer(encode(Auth{rig_proof(secret, rig_id, w->nonce)})));
          break;
        }
        if (const auto* e = std::get_if<Error>(&*f)) throw Refused(e->message);
        throw Refused("the daemon answered hello with " + std::string(frame_type_name(frame_type(*f))));
      }
    }
  } catch (const boost::system::system_error& e) {
    throw Lost("cannot reach " + host + ":" + std::to_string(port) + ": " + e.code().message());
  }
  reader_ = std::thread([this] { read_loop(); });
}

RigLink::~RigLink() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  boost::system::error_code ec;
  socket_->socket.shutdown(tcp::socket::shutdown_both, ec);
  socket_->socket.close(ec);
  if (reader_.joinable()) reader_.join();
}

void RigLink::read_loop() {
  Decoder d;
  std::vector<std::uint8_t> buf(65536);
  try {
    for (;;) {
      boost::system::error_code ec;
      const auto n = socket_->socket.read_some(asio::buffer(buf), ec);
      if (ec) {
        std::lock_guard lock(mutex_);
        if (!closing_ && lost_.empty()) lost_ = "the daemon closed the connection: " + ec.message();
        cv_.notify_all();
        return;
      }
      const auto arrived = std::chrono::steady_clock::now().time_since_epoch();
      d.feed(std::span(buf.data(), n));
      while (auto f = d.next()) {
        std::lock_guard lock(mutex_);
        if (const auto* a = std::get_if<Ack>(&*f)) {
          ack_times_.push_back({a->point, std::chrono::duration_cast<std::chrono::nanoseconds>(arrived).count()});
          if (a->status == AckStatus::rejected) {
            refused_ = "point " + std::to_string(a->point) + " rejected: " + a->message;
          } else {
            ++acknowledged_;
            if (a->status == AckStatus::stored) ++stored_;
          }
          if (outstanding_ > 0) --outstanding_;
        } else if (const auto* e = std::get_if<Error>(&*f)) {
          refused_ = e->message;
        }
        cv_.notify_all();
      }
    }
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    refused_ = std::string("bad answer from the daemon: ") + e.what();
    cv_.notify_all();
  }
}

void RigLink::check() const {
  if (!refused_.empty()) throw Refused(refused_);
  if (!lost_.empty()) throw Lost(lost_);
}

void RigLink::send(std::span<const std::uint8_t> bytes, bool ends_point) {
  {
    std::unique_lock lock(mutex_);
    check();
  }
  boost::system::error_code ec;
  asio::write(socket_->socket, asio::buffer(bytes.data(), bytes.size()), ec);
  std::unique_lock lock(mutex_);
  check();
  if (ec) throw Lost("write: " + ec.message());
  if (ends_point) {
    ++outstanding_;
    cv_.wait(lock, [&] { return outstanding_ < window_ || !refused_.empty() || !lost_.empty(); });
    check();
  }
}

std::uint32_t RigLink::drain() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return outstanding_ == 0 || !refused_.empty() || !lost_.empty(); });
  check();
  return stored_;
}

std::vector<RigLink::AckTime> RigLink::ack_times() const {
  std::lock_guard lock(mutex_);
  return ack_times_;
}

std::uint32_t RigLink::acknowledged() const {
  std::lock_guard lock(mutex_);
  return acknowledged_;
}

}  // namespace rotary::rigsim

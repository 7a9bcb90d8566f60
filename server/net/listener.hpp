#pragma once
// The accepting side both TCP servers share (private to server/net: it includes
// Asio). A listener accepts on one endpoint, refuses connections beyond its limit,
// backs off when the process runs out of descriptors or memory, and keeps the
// connections it accepted in a group so that a shutdown can reach them: first it
// asks each to close once what it is doing is done, then, after the grace period,
// cancels what is left (terminal cancellation of the connection's coroutine, as
// Beast's awaitable examples do). It learns that the last connection has ended from
// that connection's completion, not by looking.
#include <spdlog/fwd.h>

#include <boost/asio/awaitable.hpp>
#include <boost/asio/cancellation_signal.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "server/net/listen_options.hpp"

namespace rotary::net {

// A connection as its listener sees it. run() is its whole life, on executor() (its
// strand); request_close() asks it, from any thread, to end once the exchange under
// way is done.
class Connection {
 public:
  virtual ~Connection() = default;
  virtual boost::asio::any_io_executor executor() = 0;
  virtual boost::asio::awaitable<void> run() = 0;
  virtual void request_close() = 0;
};

// The connection for an accepted socket (TCP_NODELAY set), with the peer's address.
using MakeConnection =
    std::function<std::shared_ptr<Connection>(boost::asio::ip::tcp::socket socket, std::string peer)>;

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // `name` is the listener's in log lines: "http", "acquisition".
  Listener(boost::asio::io_context& io, ListenOptions options, std::string name, MakeConnection make,
           std::shared_ptr<spdlog::logger> log);
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  // Binds and starts accepting; returns the port bound. Throws on failure.
  std::uint16_t start();
  // Stops accepting and asks every connection to close. done(true) once all have
  // ended; if some are left after `grace`, they are cancelled and done(false) comes
  // once they have unwound (or 5 s later, whatever they are doing). `done` may be empty.
  void shutdown(std::chrono::milliseconds grace, std::function<void(bool clean)> done);

  [[nodiscard]] std::size_t connection_count() const;

 private:
  struct Entry {
    std::shared_ptr<Connection> connection;
    boost::asio::cancellation_signal cancel;  // emitted on the connection's executor only
  };
  boost::asio::awaitable<void> accept_loop();
  void admit(boost::asio::ip::tcp::socket socket);
  void ended(const Entry* entry);
  void cancel_all();
  void finish(bool clean);

  boost::asio::io_context& io_;
  ListenOptions options_;
  std::string name_;
  MakeConnection make_;
  std::shared_ptr<spdlog::logger> log_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer grace_timer_;

  mutable std::mutex mutex_;  // guards what follows
  std::map<const Entry*, std::shared_ptr<Entry>> entries_;
  bool stopping_ = false;
  bool acceptor_closed_ = false;
  bool forced_ = false;
  std::function<void(bool)> done_;
};

}  // namespace rotary::net

#include "server/net/listener.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/bind_cancellation_slot.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/use_awaitable.hpp>

#include <cerrno>
#include <vector>

#include "server/net/asio_support.hpp"

namespace rotary::net {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

// Out of descriptors or memory: accepting again at once would spin.
bool exhausted(const boost::system::error_code& ec) {
  return ec == asio::error::no_descriptors || ec == asio::error::no_buffer_space || ec == asio::error::no_memory ||
         ec.value() == ENFILE;
}

// The peer gave up while it was being accepted: nothing to wait for.
bool peer_gone(const boost::system::error_code& ec) {
  return ec == asio::error::connection_aborted || ec == asio::error::connection_reset;
}

}  // namespace

Listener::Listener(asio::io_context& io, ListenOptions options, std::string name, MakeConnection make,
                   std::shared_ptr<spdlog::logger> log)
    : io_(io),
      options_(std::move(options)),
      name_(std::move(name)),
      make_(std::move(make)),
      log_(std::move(log)),
      acceptor_(asio::make_strand(io)),
      grace_timer_(asio::make_strand(io)) {}

std::uint16_t Listener::start() {
  const auto port = listen_on(acceptor_, options_.address, options_.port);
  asio::co_spawn(acceptor_.get_executor(), accept_loop(), log_failure(log_, "listener"));
  return port;
}

asio::awaitable<void> Listener::accept_loop() {
  auto self = shared_from_this();
  for (;;) {
    auto [ec, socket] = co_await acceptor_.async_accept(asio::make_strand(io_), use_tuple);
    if (!acceptor_.is_open()) co_return;
    if (!ec) {
      admit(std::move(socket));
      continue;
    }
    if (peer_gone(ec)) continue;
    log_->warn("{} accept: {}", name_, ec.message());
    // Backing off frees nothing by itself, but lets connections that are ending
    // give their descriptors back before the next try.
    asio::steady_timer pause(acceptor_.get_executor(), std::chrono::milliseconds(exhausted(ec) ? 100 : 10));
    co_await pause.async_wait(use_tuple);
  }
}

void Listener::admit(tcp::socket socket) {
  boost::system::error_code ec;
  socket.set_option(tcp::no_delay(true), ec);
  std::string peer = "?";
  if (const auto ep = socket.remote_endpoint(ec); !ec)
    peer = ep.address().to_string() + ":" + std::to_string(ep.port());
  auto entry = std::make_shared<Entry>();
  try {
    entry->connection = make_(std::move(socket), peer);
  } catch (const std::exception& e) {
    log_->error("{} connection {}: {}", name_, peer, e.what());
    return;
  }
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;  // its socket closes with it
    if (entries_.size() >= options_.max_connections) {
      log_->warn("{} connection {} refused: {} connections already", name_, peer, entries_.size());
      return;
    }
    entries_.emplace(entry.get(), entry);
  }
  auto self = shared_from_this();
  auto& connection = *entry->connection;
  asio::co_spawn(connection.executor(), connection.run(),
                 asio::bind_cancellation_slot(entry->cancel.slot(), [self, entry](const std::exception_ptr& e) {
                   log_failure(self->log_, "connection")(e);
                   self->ended(entry.get());
                 }));
}

void Listener::ended(const Entry* entry) {
  bool last = false;
  bool clean = false;
  {
    std::lock_guard lock(mutex_);
    entries_.erase(entry);
    last = stopping_ && entries_.empty() && acceptor_closed_;
    clean = !forced_;
  }
  if (last) finish(clean);
}

std::size_t Listener::connection_count() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

void Listener::shutdown(std::chrono::milliseconds grace, std::function<void(bool)> done) {
  std::vector<std::shared_ptr<Entry>> live;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    done_ = std::move(done);
    for (const auto& [key, e] : entries_) live.push_back(e);
  }
  auto self = shared_from_this();
  // done() only once the acceptor is closed too: after it, a connect is refused,
  // not left waiting in the backlog of a socket nobody accepts on.
  asio::dispatch(acceptor_.get_executor(), [self] {
    boost::system::error_code ec;
    self->acceptor_.close(ec);
    bool last = false;
    bool clean = false;
    {
      std::lock_guard lock(self->mutex_);
      self->acceptor_closed_ = true;
      last = self->entries_.empty();
      clean = !self->forced_;
    }
    if (last) self->finish(clean);
  });
  if (live.empty()) return;
  // Asked once: no connection joins after stopping_ is set.
  for (const auto& e : live) e->connection->request_close();
  asio::dispatch(grace_timer_.get_executor(), [self, grace] {
    self->grace_timer_.expires_after(grace);
    self->grace_timer_.async_wait([self](const boost::system::error_code& ec) {
      if (ec) return;  // all ended in time
      self->cancel_all();
      // A handler still running (a long SQLite statement) finishes before its
      // connection can unwind; past this, stop waiting for it.
      self->grace_timer_.expires_after(std::chrono::seconds(5));
      self->grace_timer_.async_wait([self](const boost::system::error_code& ec2) {
        if (ec2) return;
        self->log_->warn("{}: {} connections still unwinding 5 s after they were cancelled", self->name_,
                         self->connection_count());
        self->finish(false);
      });
    });
  });
}

void Listener::cancel_all() {
  std::vector<std::shared_ptr<Entry>> live;
  {
    std::lock_guard lock(mutex_);
    forced_ = true;
    for (const auto& [key, e] : entries_) live.push_back(e);
  }
  for (auto& e : live) {
    asio::dispatch(e->connection->executor(), [e] { e->cancel.emit(asio::cancellation_type::terminal); });
  }
}

void Listener::finish(bool clean) {
  std::function<void(bool)> done;
  {
    std::lock_guard lock(mutex_);
    done = std::move(done_);
    done_ = nullptr;
  }
  auto self = shared_from_this();
  asio::dispatch(grace_timer_.get_executor(), [self] { self->grace_timer_.cancel(); });
  if (done) done(clean);
}

}  // namespace rotary::net

#include "server/net/acquisition_server.hpp"

#include <spdlog/spdlog.h>

#include "server/net/asio_support.hpp"

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/tcp_stream.hpp>

#include <mutex>
#include <unordered_map>

namespace rotary::net {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;
constexpr auto use_tuple = asio::as_tuple(asio::use_awaitable);

struct AcquisitionServer::Impl : std::enable_shared_from_this<AcquisitionServer::Impl> {
  Impl(IoRuntime& io_runtime, runs::PointSink& s, AcquisitionServerOptions o, std::shared_ptr<spdlog::logger> l)
      : io(io_runtime.context()),
        sink(s),
        options(std::move(o)),
        log(std::move(l)),
        acceptor(asio::make_strand(io)),
        ingest(static_cast<std::size_t>(std::max(1, options.ingest_threads))) {}

  asio::awaitable<void> accept_loop();
  asio::awaitable<void> serve(std::shared_ptr<beast::tcp_stream> stream, std::string peer);

  asio::io_context& io;
  runs::PointSink& sink;
  AcquisitionServerOptions options;
  std::shared_ptr<spdlog::logger> log;
  tcp::acceptor acceptor;
  asio::thread_pool ingest;
  std::atomic<bool> stopping{false};
  std::mutex mutex;
  std::unordered_map<beast::tcp_stream*, std::weak_ptr<beast::tcp_stream>> connections;
};

asio::awaitable<void> AcquisitionServer::Impl::serve(std::shared_ptr<beast::tcp_stream> stream, std::string peer) {
  auto self = shared_from_this();
  runs::IngestSession session(sink, peer, options.server_name);
  std::vector<std::uint8_t> buffer(std::size_t{256} << 10);
  std::uint32_t acknowledged = 0;
  std::string reason = "closed by the rig";
  try {
    for (;;) {
      stream->expires_after(options.idle_timeout);
      auto [ec, n] = co_await stream->async_read_some(asio::buffer(buffer), use_tuple);
      if (ec) {
        if (ec == beast::error::timeout) {
          reason = "idle for " + std::to_string(options.idle_timeout.count()) + " ms";
        } else if (ec != asio::error::eof) {
          reason = ec.message();
        }
        break;
      }
      auto feed = [&session, &buffer, n = n]() -> asio::awaitable<runs::IngestSession::Output> {
        co_return session.feed(std::span<const std::uint8_t>(buffer.data(), n));
      };
      auto out = co_await asio::co_spawn(ingest, std::move(feed), asio::use_awaitable);
      acknowledged += out.points_acknowledged;
      if (!out.reply.empty()) {
        stream->expires_after(options.write_timeout);
        auto [wec, wn] = co_await asio::async_write(*stream, asio::buffer(out.reply), use_tuple);
        if (wec) {
          reason = "write: " + wec.message();
          break;
        }
      }
      if (out.close) {
        reason = out.reason;
        log->warn("rig connection {} ({}) refused: {}", peer, session.rig_id().empty() ? "no hello" : session.rig_id(),
                  out.reason);
        break;
      }
    }
  } catch (const std::exception& e) {
    reason = e.what();
  }
  boost::system::error_code ignored;
  stream->socket().shutdown(tcp::socket::shutdown_both, ignored);
  stream->close();
  {
    std::lock_guard lock(mutex);
    connections.erase(stream.get());
  }
  log->info("rig connection {} ({}) ended: {}; {} points acknowledged, {} samples", peer,
            session.rig_id().empty() ? "no hello" : session.rig_id(), reason, acknowledged, session.samples_received());
}

asio::awaitable<void> AcquisitionServer::Impl::accept_loop() {
  auto self = shared_from_this();
  for (;;) {
    auto [ec, socket] = co_await acceptor.async_accept(asio::make_strand(io), use_tuple);
    if (stopping.load() || !acceptor.is_open()) co_return;
    if (ec) {
      log->warn("acquisition accept: {}", ec.message());
      asio::steady_timer t(acceptor.get_executor(), std::chrono::milliseconds(100));
      co_await t.async_wait(use_tuple);
      continue;
    }
    boost::system::error_code opt_ec;
    socket.set_option(tcp::no_delay(true), opt_ec);
    std::string peer = "?";
    if (const auto ep = socket.remote_endpoint(opt_ec); !opt_ec) {
      peer = ep.address().to_string() + ":" + std::to_string(ep.port());
    }
    auto stream = std::make_shared<beast::tcp_stream>(std::move(socket));
    {
      std::lock_guard lock(mutex);
      if (connections.size() >= options.max_connections) {
        log->warn("rig connection {} refused: {} connections already", peer, connections.size());
        stream->close();
        continue;
      }
      connections.emplace(stream.get(), stream);
    }
    log->info("rig connection from {}", peer);
    auto exec = stream->get_executor();
    asio::co_spawn(exec, serve(stream, peer), log_failure(log, "rig connection"));
  }
}

AcquisitionServer::AcquisitionServer(IoRuntime& io, runs::PointSink& sink, AcquisitionServerOptions options,
                                     std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_shared<Impl>(io, sink, std::move(options), std::move(log))) {}

AcquisitionServer::~AcquisitionServer() {
  impl_->ingest.stop();
  impl_->ingest.join();
}

std::uint16_t AcquisitionServer::start() {
  auto& a = impl_->acceptor;
  const auto port = listen_on(a, impl_->options.address, impl_->options.port);
  asio::co_spawn(a.get_executor(), impl_->accept_loop(), log_failure(impl_->log, "acquisition listener"));
  return port;
}

void AcquisitionServer::shutdown() {
  auto impl = impl_;
  impl->stopping = true;
  asio::dispatch(impl->acceptor.get_executor(), [impl] {
    boost::system::error_code ec;
    impl->acceptor.close(ec);
  });
  std::vector<std::shared_ptr<beast::tcp_stream>> live;
  {
    std::lock_guard lock(impl->mutex);
    for (auto& [p, w] : impl->connections) {
      if (auto s = w.lock()) live.push_back(std::move(s));
    }
  }
  for (auto& s : live) {
    asio::dispatch(s->get_executor(), [s] { s->close(); });
  }
}

}  // namespace rotary::net

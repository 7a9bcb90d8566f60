#include "server/net/acquisition_server.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/tcp_stream.hpp>

#include "server/net/asio_support.hpp"
#include "server/net/listener.hpp"

namespace rotary::net {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;

namespace {

// What the rig connections of one server share.
struct RigContext {
  RigContext(runs::PointSink& s, AcquisitionServerOptions o, std::shared_ptr<spdlog::logger> l)
      : sink(s),
        options(std::move(o)),
        log(std::move(l)),
        ingest(static_cast<std::size_t>(std::max(1, options.ingest_threads))) {}
  runs::PointSink& sink;
  AcquisitionServerOptions options;
  std::shared_ptr<spdlog::logger> log;
  asio::thread_pool ingest;  // decoding and storing wait for SQLite: never on an io thread
};

// One rig's connection: bytes read are fed to its IngestSession on the ingest pool,
// the replies written back, and nothing more is read until that is done.
class RigConnection final : public Connection, public std::enable_shared_from_this<RigConnection> {
 public:
  RigConnection(tcp::socket socket, std::string peer, std::shared_ptr<RigContext> ctx)
      : stream_(std::move(socket)),
        peer_(std::move(peer)),
        ctx_(std::move(ctx)),
        session_(ctx_->sink, peer_, ctx_->options.server_name),
        buffer_(std::size_t{256} << 10) {}

  asio::any_io_executor executor() override { return stream_.get_executor(); }
  asio::awaitable<void> run() override;
  // A rig has no exchange to finish: unacknowledged points are sent again on reconnection.
  void request_close() override {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->stream_.close(); });
  }

 private:
  // One read and what it brings back; false ends the connection, with `reason_`.
  asio::awaitable<bool> exchange();
  [[nodiscard]] std::string rig_name() const {
    return session_.rig_id().empty() ? std::string("no hello") : session_.rig_id();
  }

  beast::tcp_stream stream_;
  std::string peer_;
  std::shared_ptr<RigContext> ctx_;
  runs::IngestSession session_;
  std::vector<std::uint8_t> buffer_;
  std::uint32_t acknowledged_ = 0;
  std::string reason_ = "closed by the rig";
};

asio::awaitable<void> RigConnection::run() {
  auto self = shared_from_this();
  ctx_->log->info("rig connection from {}", peer_);
  try {
    while (co_await exchange()) {
    }
  } catch (const std::exception& e) {
    reason_ = e.what();
  }
  boost::system::error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  stream_.close();
  ctx_->log->info("rig connection {} ({}) ended: {}; {} points acknowledged, {} samples", peer_, rig_name(), reason_,
                  acknowledged_, session_.samples_received());
}

asio::awaitable<bool> RigConnection::exchange() {
  const auto& opt = ctx_->options;
  stream_.expires_after(opt.idle_timeout);
  auto [ec, n] = co_await stream_.async_read_some(asio::buffer(buffer_), use_tuple);
  if (ec) {
    if (ec == beast::error::timeout) {
      reason_ = "idle for " + std::to_string(opt.idle_timeout.count()) + " ms";
    } else if (ec != asio::error::eof) {
      reason_ = ec.message();
    }
    co_return false;
  }
  auto feed = [this, n = n]() -> asio::awaitable<runs::IngestSession::Output> {
    co_return session_.feed(std::span<const std::uint8_t>(buffer_.data(), n));
  };
  auto out = co_await asio::co_spawn(ctx_->ingest, std::move(feed), asio::use_awaitable);
  acknowledged_ += out.points_acknowledged;
  if (!out.reply.empty()) {
    stream_.expires_after(opt.write_timeout);
    auto [wec, wn] = co_await asio::async_write(stream_, asio::buffer(out.reply), use_tuple);
    if (wec) {
      reason_ = "write: " + wec.message();
      co_return false;
    }
  }
  if (out.close) {
    reason_ = out.reason;
    ctx_->log->warn("rig connection {} ({}) refused: {}", peer_, rig_name(), out.reason);
    co_return false;
  }
  co_return true;
}

}  // namespace

struct AcquisitionServer::Impl {
  std::shared_ptr<RigContext> context;
  std::shared_ptr<Listener> listener;
};

AcquisitionServer::AcquisitionServer(IoRuntime& io, runs::PointSink& sink, AcquisitionServerOptions options,
                                     std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>()) {
  const ListenOptions listen = options.listen;
  impl_->context = std::make_shared<RigContext>(sink, std::move(options), log);
  impl_->listener = std::make_shared<Listener>(
      io.context(), listen, "acquisition",
      [context = impl_->context](tcp::socket socket, std::string peer) {
        return std::make_shared<RigConnection>(std::move(socket), std::move(peer), context);
      },
      std::move(log));
}

AcquisitionServer::~AcquisitionServer() {
  impl_->context->ingest.stop();
  impl_->context->ingest.join();
}

std::uint16_t AcquisitionServer::start() { return impl_->listener->start(); }

void AcquisitionServer::shutdown() { impl_->listener->shutdown(std::chrono::milliseconds(0), {}); }

}  // namespace rotary::net

#include "server/net/acquisition_server.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/tcp_stream.hpp>

#include <atomic>
#include <list>
#include <mutex>

#include "server/net/asio_support.hpp"
#include "server/net/listener.hpp"

namespace rotary::net {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

class RigConnection;

// What the rig connections of one server share: the places of connections still
// to authenticate (oldest first), the count of authenticated rigs, the open points'
// memory, and the throttle on audited refusals.
struct RigContext {
  RigContext(runs::PointSink& s, runs::RigKeys& k, AcquisitionServerOptions o, std::shared_ptr<spdlog::logger> l)
      : sink(s),
        keys(k),
        options(std::move(o)),
        log(std::move(l)),
        budget(options.max_open_point_bytes),
        ingest(static_cast<std::size_t>(std::max(1, options.ingest_threads))) {}
  runs::PointSink& sink;
  runs::RigKeys& keys;
  AcquisitionServerOptions options;
  std::shared_ptr<spdlog::logger> log;
  runs::OpenPointBudget budget;
  asio::thread_pool ingest;  // decoding and storing wait for SQLite: never on an io thread

  std::mutex mutex;  // guards pending and the throttle
  std::list<std::weak_ptr<RigConnection>> pending;
  std::atomic<std::size_t> authenticated{0};
  Clock::time_point throttle_start = Clock::now();
  std::size_t refusals_in_minute = 0;
  std::uint64_t refusals_not_audited = 0;

  // A new connection takes a place; the oldest is given up if there is none left.
  std::shared_ptr<RigConnection> enter(const std::shared_ptr<RigConnection>& c);
  void leave_pending(const RigConnection* c);
  bool claim_slot();
  void audit(RigSessionAudit a);
};

// One rig's connection: bytes read are fed to its IngestSession on the ingest pool,
// the replies written back, and nothing more is read until that is done.
class RigConnection final : public Connection, public std::enable_shared_from_this<RigConnection> {
 public:
  RigConnection(tcp::socket socket, std::string peer, std::shared_ptr<RigContext> ctx)
      : stream_(std::move(socket)),
        peer_(std::move(peer)),
        ctx_(std::move(ctx)),
        session_(ctx_->sink, {.peer = peer_,
                              .server_name = ctx_->options.server_name,
                              .keys = &ctx_->keys,
                              .max_point_bytes = ctx_->options.max_point_bytes,
                              .budget = &ctx_->budget}),
        buffer_(std::size_t{256} << 10),
        deadline_(stream_.get_executor()) {}

  asio::any_io_executor executor() override { return stream_.get_executor(); }
  asio::awaitable<void> run() override;
  // A rig has no exchange to finish: unacknowledged points are sent again on reconnection.
  void request_close() override {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->stream_.close(); });
  }
  // Given up for a newer connection while it had not authenticated.
  void evict() {
    evicted_ = true;
    request_close();
  }

 private:
  // One read and what it brings back; false ends the connection, with `reason_`.
  asio::awaitable<bool> exchange();
  asio::awaitable<bool> deliver(runs::IngestSession::Output out);
  asio::awaitable<runs::IngestSession::Output> feed(std::size_t n);
  asio::awaitable<void> refuse(acquisition::ErrorCode code, std::string message);
  void arm_timer();
  [[nodiscard]] std::string timeout_reason() const;
  bool keeps_rate(std::size_t n);
  void finish();
  [[nodiscard]] std::string rig_name() const {
    return session_.rig_id().empty() ? std::string("no hello") : session_.rig_id();
  }

  beast::tcp_stream stream_;
  std::string peer_;
  std::shared_ptr<RigContext> ctx_;
  runs::IngestSession session_;
  std::vector<std::uint8_t> buffer_;
  // The read's deadline is a timer of our own, not the stream's (which would close
  // the socket): on expiry the read is cancelled and an error frame can still say why.
  asio::steady_timer deadline_;
  std::uint64_t deadline_generation_ = 0;
  bool timed_out_ = false;
  const Clock::time_point accepted_ = Clock::now();
  std::optional<Clock::time_point> busy_since_;  // the rate window under way
  std::size_t busy_bytes_ = 0;
  bool holds_slot_ = false;
  std::atomic<bool> evicted_{false};
  std::uint32_t acknowledged_ = 0;
  std::string reason_ = "closed by the rig";
};

std::shared_ptr<RigConnection> RigContext::enter(const std::shared_ptr<RigConnection>& c) {
  std::lock_guard lock(mutex);
  pending.push_back(c);
  if (pending.size() <= options.max_pending) return nullptr;
  auto oldest = pending.front().lock();
  pending.pop_front();
  return oldest;
}

void RigContext::leave_pending(const RigConnection* c) {
  std::lock_guard lock(mutex);
  pending.remove_if([c](const std::weak_ptr<RigConnection>& w) {
    const auto p = w.lock();
    return !p || p.get() == c;
  });
}

bool RigContext::claim_slot() {
  std::size_t n = authenticated.load();
  do {
    if (n >= options.listen.max_connections) return false;
  } while (!authenticated.compare_exchange_weak(n, n + 1));
  return true;
}

// Authenticated sessions are always audited; refusals at most so many a minute (a
// flood of them must not fill the log), with a count of those left out.
void RigContext::audit(RigSessionAudit a) {
  if (!options.audit) return;
  if (!a.authenticated) {
    std::lock_guard lock(mutex);
    const auto now = Clock::now();
    if (now - throttle_start >= std::chrono::minutes(1)) {
      throttle_start = now;
      refusals_in_minute = 0;
    }
    if (++refusals_in_minute > options.audited_refusals_per_minute) {
      ++refusals_not_audited;
      return;
    }
    a.refusals_not_audited = std::exchange(refusals_not_audited, 0);
  }
  asio::post(ingest, [fn = options.audit, a = std::move(a), log = log] {
    try {
      fn(a);
    } catch (const std::exception& e) {
      log->warn("rig session of {} from {} not audited: {}", a.rig_id, a.peer, e.what());
    }
  });
}

asio::awaitable<void> RigConnection::run() {
  auto self = shared_from_this();
  ctx_->log->info("rig connection from {}", peer_);
  if (auto oldest = ctx_->enter(self)) {
    oldest->evict();
  }
  try {
    while (co_await exchange()) {
    }
  } catch (const std::exception& e) {
    reason_ = e.what();
  }
  boost::system::error_code ignored;
  stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  stream_.close();
  finish();
}

void RigConnection::finish() {
  if (holds_slot_) {
    --ctx_->authenticated;
  } else {
    ctx_->leave_pending(this);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - accepted_).count();
  ctx_->log->info("rig connection {} ({}) ended: {}; {} points acknowledged, {} samples", peer_, rig_name(), reason_,
                  acknowledged_, session_.samples_received());
  ctx_->audit({session_.rig_id(), peer_, holds_slot_, reason_, acknowledged_, session_.samples_received(), seconds, 0});
}

// Until the rig has proved its secret, the deadline counts from the connection's
// start, whatever arrives; in a frame or a point, a stall is bounded by the rate
// window; between points the rig may be quiet for the idle timeout.
void RigConnection::arm_timer() {
  const auto& opt = ctx_->options;
  if (!holds_slot_) {
    deadline_.expires_at(accepted_ + opt.hello_timeout);
  } else if (session_.busy()) {
    deadline_.expires_after(std::min(opt.idle_timeout, opt.rate_window));
  } else {
    deadline_.expires_after(opt.idle_timeout);
  }
  timed_out_ = false;
  // A handler that was already queued when the read completed must not cancel the next one.
  deadline_.async_wait([self = weak_from_this(), generation = ++deadline_generation_](boost::system::error_code ec) {
    const auto c = self.lock();
    if (ec || !c || generation != c->deadline_generation_) return;
    c->timed_out_ = true;
    boost::system::error_code ignored;
    c->stream_.socket().cancel(ignored);
  });
}

std::string RigConnection::timeout_reason() const {
  const auto& opt = ctx_->options;
  if (!holds_slot_) {
    return "no proof of a registered rig's secret within " + std::to_string(opt.hello_timeout.count()) +
           " ms of connecting";
  }
  if (session_.busy()) {
    return "nothing for " + std::to_string(std::min(opt.idle_timeout, opt.rate_window).count()) +
           " ms in the middle of a frame or a point";
  }
  return "idle for " + std::to_string(opt.idle_timeout.count()) + " ms";
}

// The minimum data rate, over each window spent in the middle of a frame or point.
bool RigConnection::keeps_rate(std::size_t n) {
  if (!holds_slot_ || !session_.busy()) {
    busy_since_.reset();
    return true;
  }
  const auto now = Clock::now();
  if (!busy_since_) {
    busy_since_ = now;
    busy_bytes_ = n;
    return true;
  }
  busy_bytes_ += n;
  const double elapsed_s = std::chrono::duration<double>(now - *busy_since_).count();
  if (elapsed_s < std::chrono::duration<double>(ctx_->options.rate_window).count()) return true;
  const double rate = static_cast<double>(busy_bytes_) / elapsed_s;
  if (rate < static_cast<double>(ctx_->options.min_rate_bytes_s)) return false;
  busy_since_ = now;
  busy_bytes_ = 0;
  return true;
}

asio::awaitable<void> RigConnection::refuse(acquisition::ErrorCode code, std::string message) {
  reason_ = std::move(message);
  ctx_->log->warn("rig connection {} ({}) refused: {}", peer_, rig_name(), reason_);
  const auto bytes = acquisition::encode(acquisition::Error{code, reason_});
  stream_.expires_after(ctx_->options.write_timeout);
  co_await asio::async_write(stream_, asio::buffer(bytes), use_tuple);
}

asio::awaitable<runs::IngestSession::Output> RigConnection::feed(std::size_t n) {
  auto work = [this, n]() -> asio::awaitable<runs::IngestSession::Output> {
    co_return session_.feed(std::span<const std::uint8_t>(buffer_.data(), n));
  };
  co_return co_await asio::co_spawn(ctx_->ingest, std::move(work), asio::use_awaitable);
}

asio::awaitable<bool> RigConnection::exchange() {
  arm_timer();
  stream_.expires_never();
  auto [ec, n] = co_await stream_.async_read_some(asio::buffer(buffer_), use_tuple);
  ++deadline_generation_;
  deadline_.cancel();
  if (ec) {
    if (evicted_) {
      reason_ = "given up for a newer connection: " + std::to_string(ctx_->options.max_pending) +
                " others were waiting to authenticate";
    } else if (timed_out_) {
      if (holds_slot_ && !session_.busy()) {
        reason_ = timeout_reason();
      } else {
        co_await refuse(acquisition::ErrorCode::too_slow, timeout_reason());
      }
    } else if (ec != asio::error::eof) {
      reason_ = ec.message();
    }
    co_return false;
  }
  if (!keeps_rate(n)) {
    co_await refuse(acquisition::ErrorCode::too_slow,
                    "slower than " + std::to_string(ctx_->options.min_rate_bytes_s) +
                        " bytes/s in the middle of a frame or a point (the rig port's minimum rate)");
    co_return false;
  }
  co_return co_await deliver(co_await feed(n));
}

// Writes what the session answered; on the rig's proof, claims a slot and feeds the
// session on from there.
asio::awaitable<bool> RigConnection::deliver(runs::IngestSession::Output out) {
  for (;;) {
    acknowledged_ += out.points_acknowledged;
    if (!out.reply.empty()) {
      stream_.expires_after(ctx_->options.write_timeout);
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
    if (!out.authenticated) co_return true;
    ctx_->leave_pending(this);
    if (!ctx_->claim_slot()) {
      co_await refuse(acquisition::ErrorCode::busy, "all " + std::to_string(ctx_->options.listen.max_connections) +
                                                        " slots for authenticated rigs are taken");
      co_return false;
    }
    holds_slot_ = true;
    ctx_->log->info("rig connection {} authenticated as rig '{}'", peer_, session_.rig_id());
    out = co_await feed(0);
  }
}

}  // namespace

struct AcquisitionServer::Impl {
  std::shared_ptr<RigContext> context;
  std::shared_ptr<Listener> listener;
};

AcquisitionServer::AcquisitionServer(IoRuntime& io, runs::PointSink& sink, runs::RigKeys& keys,
                                     AcquisitionServerOptions options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>()) {
  ListenOptions listen = options.listen;
  // The listener's own limit counts the places of connections still to authenticate too.
  listen.max_connections += options.max_pending;
  impl_->context = std::make_shared<RigContext>(sink, keys, std::move(options), log);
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

void AcquisitionServer::drain() { impl_->context->ingest.join(); }

std::size_t AcquisitionServer::authenticated_rigs() const { return impl_->context->authenticated.load(); }

std::size_t AcquisitionServer::open_point_bytes() const { return impl_->context->budget.used(); }

}  // namespace rotary::net

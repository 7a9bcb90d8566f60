#include "server/net/http_server.hpp"

#include "server/api/problem.hpp"

#include <spdlog/spdlog.h>

#include "server/net/asio_support.hpp"

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/detached.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/this_coro.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>

#include <array>
#include <atomic>
#include <mutex>
#include <random>
#include <unordered_map>

namespace rotary::net {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
constexpr auto use_tuple = asio::as_tuple(asio::use_awaitable);

namespace {

std::string make_request_id_prefix() {
  std::random_device rd;
  const auto v = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  static constexpr char digits[] = "0123456789abcdef";
  std::string s;
  for (int i = 0; i < 8; ++i) s += digits[(v >> (4 * i)) & 0xf];
  return s;
}

bool acceptable_request_id(std::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    const bool ok =
        (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '-' || c == '_' || c == '.';
    if (!ok) return false;
  }
  return true;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

class Session;

struct HttpServer::Impl : std::enable_shared_from_this<HttpServer::Impl> {
  Impl(IoRuntime& io_runtime, const api::Router& r, HttpServerOptions o, RequestObserver obs,
       std::shared_ptr<spdlog::logger> l)
      : io(io_runtime.context()),
        router(r),
        options(std::move(o)),
        observer(std::move(obs)),
        log(std::move(l)),
        acceptor(asio::make_strand(io)),
        handlers(static_cast<std::size_t>(options.handler_threads)),
        id_prefix(make_request_id_prefix()) {}

  asio::awaitable<void> accept_loop();
  void add(const std::shared_ptr<Session>& s);
  void remove(Session* s);
  std::string next_request_id() { return id_prefix + "-" + std::to_string(++request_counter); }

  asio::io_context& io;
  const api::Router& router;
  HttpServerOptions options;
  RequestObserver observer;
  std::shared_ptr<spdlog::logger> log;
  tcp::acceptor acceptor;
  asio::thread_pool handlers;
  std::string id_prefix;
  std::atomic<std::uint64_t> request_counter{0};
  std::atomic<bool> stopping{false};

  std::mutex sessions_mutex;
  std::unordered_map<Session*, std::weak_ptr<Session>> sessions;
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, std::shared_ptr<HttpServer::Impl> server)
      : stream_(std::move(socket)), server_(std::move(server)) {
    boost::system::error_code ec;
    const auto ep = stream_.socket().remote_endpoint(ec);
    if (!ec) remote_ = ep.address().to_string() + ":" + std::to_string(ep.port());
  }

  asio::any_io_executor executor() { return stream_.get_executor(); }

  asio::awaitable<void> run(std::shared_ptr<Session> self);

  // On the session's strand: close now if waiting for a request, else after this one.
  void begin_close() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      self->closing_ = true;
      if (self->idle_) self->stream_.close();
      if (self->event_timer_) self->event_timer_->cancel();  // an event stream ends
    });
  }
  void force_close() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->stream_.close(); });
  }

 private:
  asio::awaitable<bool> serve_one(bool first);
  asio::awaitable<void> linger();
  // Moves the body out of `resp`.
  asio::awaitable<void> write(api::Response& resp, bool keep_alive, const std::string& request_id);
  asio::awaitable<void> write_streamed(const api::Response& resp, bool keep_alive, const std::string& request_id);
  asio::awaitable<void> write_events(const api::Response& resp, const std::string& request_id);
  asio::awaitable<void> write_piece(std::string_view piece, bool chunked);
  void record(const api::Request& req, const api::Response& resp, Clock::time_point t0);
  api::Response problem(int status, std::string_view slug, std::string_view title, std::string_view detail) {
    return api::problem_response(status, slug, title, detail);
  }

  beast::tcp_stream stream_;
  std::shared_ptr<HttpServer::Impl> server_;
  beast::flat_buffer buffer_;
  std::string remote_;
  bool idle_ = false;
  bool closing_ = false;
  unsigned version_ = 11;                            // of the request being answered
  bool head_ = false;                                // answering HEAD: headers only
  std::shared_ptr<asio::steady_timer> event_timer_;  // while serving an event stream
};

void HttpServer::Impl::add(const std::shared_ptr<Session>& s) {
  std::lock_guard lock(sessions_mutex);
  sessions.emplace(s.get(), s);
}

void HttpServer::Impl::remove(Session* s) {
  std::lock_guard lock(sessions_mutex);
  sessions.erase(s);
}

asio::awaitable<void> Session::run(std::shared_ptr<Session> self) {
  // `self` keeps the session alive for as long as this frame lives.
  try {
    for (bool first = true;; first = false) {
      const bool more = co_await serve_one(first);
      if (!more) break;
    }
    co_await linger();
  } catch (const boost::system::system_error& e) {
    // A client that goes away mid-response (a watcher closing its event stream, a
    // download cancelled) is ordinary; anything else is worth a warning.
    const auto ec = e.code();
    const bool client_left =
        ec == asio::error::broken_pipe || ec == asio::error::connection_reset || ec == asio::error::eof;
    if (client_left) {
      server_->log->debug("http session {}: {}", remote_, e.what());
    } else {
      server_->log->warn("http session {}: {}", remote_, e.what());
    }
  } catch (const std::exception& e) {
    server_->log->warn("http session {}: {}", remote_, e.what());
  } catch (...) {
    server_->log->warn("http session {}: unknown exception", remote_);
  }
  stream_.close();
  server_->remove(self.get());
}

// Closing with unread input makes the kernel send a reset, which can destroy the
// answer in flight (a 413 to a client still sending its body). So: stop sending,
// read and drop what still comes for a moment, then close.
asio::awaitable<void> Session::linger() {
  boost::system::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  if (ec) co_return;
  stream_.expires_after(std::chrono::seconds(2));
  std::array<char, 16384> scratch{};
  std::size_t dropped = 0;
  constexpr std::size_t max_dropped = std::size_t{64} << 20;
  while (dropped < max_dropped) {
    auto [rec, n] = co_await stream_.async_read_some(asio::buffer(scratch), use_tuple);
    if (rec) break;
    dropped += n;
  }
}

// Serves one request; false when the connection should close.
asio::awaitable<bool> Session::serve_one(bool first) {
  const auto& opt = server_->options;
  if (buffer_.size() == 0) {
    // Waiting for a request: the idle timeout, or the header timeout on a new connection.
    if (closing_) co_return false;
    idle_ = true;
    stream_.expires_after(first ? opt.header_timeout : opt.idle_timeout);
    auto [ec, n] = co_await stream_.async_read_some(buffer_.prepare(8192), use_tuple);
    idle_ = false;
    if (ec) co_return false;
    buffer_.commit(n);
  }
  stream_.expires_after(opt.header_timeout);
  http::request_parser<http::empty_body> head_parser;
  head_parser.header_limit(static_cast<std::uint32_t>(opt.header_limit_bytes));
  // The route decides the body limit (preflight); Beast's default would refuse a
  // declared length over 1 MiB while still reading the header, as a parse error.
  head_parser.body_limit(boost::none);
  auto [hec, hn] = co_await http::async_read_header(stream_, buffer_, head_parser, use_tuple);
  const auto t0 = Clock::now();
  api::Request req;
  req.request_id = server_->next_request_id();
  if (hec) {
    if (hec == beast::error::timeout || hec == asio::error::eof || hec == asio::error::connection_reset ||
        hec == asio::error::operation_aborted) {
      co_return false;
    }
    const bool too_big = hec == http::error::header_limit;
    api::Response resp =
        too_big ? problem(431, "headers-too-large", "Request header fields too large",
                          "the request header exceeds " + std::to_string(opt.header_limit_bytes) + " bytes")
                : problem(400, "bad-request", "Bad request", "malformed HTTP request: " + hec.message());
    co_await write(resp, false, req.request_id);
    record(req, resp, t0);
    co_return false;
  }
  const auto& head = head_parser.get();
  req.method = api::method_from_name(head.method_string());
  version_ = head.version() < 11 ? 10 : 11;
  head_ = req.method == api::Method::head;
  req.target = std::string(head.target());
  for (const auto& f : head) req.headers.push_back({lower(f.name_string()), std::string(f.value())});
  if (auto id = req.header("x-request-id"); id && acceptable_request_id(*id)) req.request_id = std::string(*id);
  const bool keep_alive_requested = head.keep_alive();
  const bool has_body = head_parser.content_length().value_or(0) > 0 || head_parser.chunked();

  api::Preflight pre = server_->router.preflight(req);
  if (pre.reject) {
    // The body, if any, is left unread: the connection must close after the answer.
    const bool keep = keep_alive_requested && !has_body && !closing_;
    co_await write(*pre.reject, keep, req.request_id);
    record(req, *pre.reject, t0);
    co_return keep;
  }
  if (has_body) {
    if (const auto expect = req.header("expect"); expect && lower(*expect) == "100-continue") {
      http::response<http::empty_body> cont{http::status::continue_, head.version()};
      stream_.expires_after(opt.write_timeout);
      auto [cec, cn] = co_await http::async_write(stream_, cont, use_tuple);
      if (cec) co_return false;
    }
    http::request_parser<http::string_body> body_parser{std::move(head_parser)};
    body_parser.body_limit(pre.body_limit);
    stream_.expires_after(opt.body_timeout);
    auto [bec, bn] = co_await http::async_read(stream_, buffer_, body_parser, use_tuple);
    if (bec) {
      if (bec != http::error::body_limit) co_return false;
      api::Response resp =
          problem(413, "payload-too-large", "Payload too large",
                  "the body exceeds the limit of " + std::to_string(pre.body_limit) + " bytes on this route");
      co_await write(resp, false, req.request_id);
      record(req, resp, t0);
      co_return false;
    }
    req.body = std::move(body_parser.get().body());
  }
  req.body_expected = has_body;

  // Handlers block on SQLite: run them on the handler pool, then resume on our strand.
  auto handle = [&]() -> asio::awaitable<api::Response> {
    try {
      co_return server_->router.handle(req);
    } catch (const std::exception& e) {
      server_->log->error("request {}: unhandled: {}", req.request_id, e.what());
      co_return api::problem_response(500, "internal", "Internal error", "an internal error occurred");
    }
  };
  api::Response resp = co_await asio::co_spawn(server_->handlers, std::move(handle), asio::use_awaitable);
  const bool keep = keep_alive_requested && !closing_ && !server_->stopping.load();
  if (resp.events) {
    co_await write_events(resp, req.request_id);
    record(req, resp, t0);
    co_return false;
  }
  if (resp.stream) {
    co_await write_streamed(resp, keep, req.request_id);
    if (version_ < 11) {
      record(req, resp, t0);
      co_return false;  // the body ended with the connection
    }
  } else {
    co_await write(resp, keep, req.request_id);
  }
  record(req, resp, t0);
  co_return keep;
}

asio::awaitable<void> Session::write(api::Response& resp, bool keep_alive, const std::string& request_id) {
  http::response<http::string_body> out{static_cast<http::status>(resp.status), version_};
  out.set(http::field::server, "rotaryd");
  out.set("x-request-id", request_id);
  if (!resp.content_type.empty()) out.set(http::field::content_type, resp.content_type);
  for (const auto& h : resp.headers) out.set(h.name, h.value);
  out.keep_alive(keep_alive);
  if (head_) {
    // The length the GET would have, and no body: the next response must not be
    // mistaken for one.
    out.content_length(resp.body.size());
  } else {
    out.body() = std::move(resp.body);
    out.prepare_payload();
  }
  stream_.expires_after(server_->options.write_timeout);
  http::response_serializer<http::string_body> sr{out};
  // Never co_await inside ?: — GCC 12 miscompiles it (seen here: heap corruption).
  boost::system::error_code ec;
  if (head_) {
    std::tie(ec, std::ignore) = co_await http::async_write_header(stream_, sr, use_tuple);
  } else {
    std::tie(ec, std::ignore) = co_await http::async_write(stream_, sr, use_tuple);
  }
  if (ec) throw boost::system::system_error(ec, "write");
}

asio::awaitable<void> Session::write_streamed(const api::Response& resp, bool keep_alive,
                                              const std::string& request_id) {
  // HTTP/1.0 has no chunked encoding: the body then ends when the connection does.
  const bool chunked = version_ >= 11;
  http::response<http::empty_body> out{static_cast<http::status>(resp.status), version_};
  out.set(http::field::server, "rotaryd");
  out.set("x-request-id", request_id);
  if (!resp.content_type.empty()) out.set(http::field::content_type, resp.content_type);
  for (const auto& h : resp.headers) out.set(h.name, h.value);
  out.keep_alive(keep_alive && chunked);
  out.chunked(chunked);
  http::response_serializer<http::empty_body> sr{out};
  stream_.expires_after(server_->options.write_timeout);
  auto [hec, hn] = co_await http::async_write_header(stream_, sr, use_tuple);
  if (hec) throw boost::system::system_error(hec, "write header");
  if (head_) co_return;
  std::string chunk;
  for (bool more = true; more;) {
    chunk.clear();
    // The producer may read the database: it runs on the handler pool as well.
    auto produce = [&]() -> asio::awaitable<bool> { co_return resp.stream(chunk); };
    more = co_await asio::co_spawn(server_->handlers, std::move(produce), asio::use_awaitable);
    if (chunk.empty()) continue;
    stream_.expires_after(server_->options.write_timeout);
    if (chunked) {
      const auto piece = http::make_chunk(asio::buffer(chunk));
      auto [ec, n] = co_await asio::async_write(stream_, piece, use_tuple);
      if (ec) throw boost::system::system_error(ec, "write chunk");
    } else {
      auto [ec, n] = co_await asio::async_write(stream_, asio::buffer(chunk), use_tuple);
      if (ec) throw boost::system::system_error(ec, "write");
    }
  }
  if (chunked) {
    stream_.expires_after(server_->options.write_timeout);
    const auto last = http::make_chunk_last();
    auto [lec, ln] = co_await asio::async_write(stream_, last, use_tuple);
    if (lec) throw boost::system::system_error(lec, "write last chunk");
  }
}

asio::awaitable<void> Session::write_piece(std::string_view piece, bool chunked) {
  stream_.expires_after(server_->options.write_timeout);
  boost::system::error_code ec;
  if (chunked) {
    std::tie(ec, std::ignore) = co_await asio::async_write(stream_, http::make_chunk(asio::buffer(piece)), use_tuple);
  } else {
    std::tie(ec, std::ignore) = co_await asio::async_write(stream_, asio::buffer(piece), use_tuple);
  }
  if (ec) throw boost::system::system_error(ec, "write event");
}

// Server-sent events: what the feed has ready is written as it comes; a comment
// line every 15 s keeps proxies from closing the connection and finds a client that
// has gone. The stream ends when the feed does (a client too slow for its queue),
// when the client goes, or at shutdown.
asio::awaitable<void> Session::write_events(const api::Response& resp, const std::string& request_id) {
  struct CloseFeed {
    const std::shared_ptr<api::EventFeed>& feed;
    ~CloseFeed() { feed->close(); }
  } close_feed{resp.events};
  const bool chunked = version_ >= 11;
  http::response<http::empty_body> out{static_cast<http::status>(resp.status), version_};
  out.set(http::field::server, "rotaryd");
  out.set("x-request-id", request_id);
  out.set(http::field::content_type, resp.content_type);
  for (const auto& h : resp.headers) out.set(h.name, h.value);
  out.keep_alive(false);
  out.chunked(chunked);
  http::response_serializer<http::empty_body> sr{out};
  stream_.expires_after(server_->options.write_timeout);
  auto [hec, hn] = co_await http::async_write_header(stream_, sr, use_tuple);
  if (hec) throw boost::system::system_error(hec, "write header");
  if (head_) co_return;
  auto timer = std::make_shared<asio::steady_timer>(stream_.get_executor());
  event_timer_ = timer;
  // The waker runs on the publisher's thread: it only posts to our strand, where it
  // notes that events are ready and ends the wait. Events published while a write
  // is under way find no wait to end, so the note sends the loop round again instead
  // of leaving them for the next event (or the next keep-alive) to bring.
  auto ready = std::make_shared<bool>(false);
  resp.events->on_ready([weak = std::weak_ptr(timer), ready, exec = stream_.get_executor()] {
    asio::post(exec, [weak, ready] {
      *ready = true;
      if (auto t = weak.lock()) t->cancel();
    });
  });
  std::string chunk;
  for (;;) {
    *ready = false;
    chunk.clear();
    const bool live = resp.events->next(chunk);
    if (!chunk.empty()) co_await write_piece(chunk, chunked);
    if (!live || closing_ || server_->stopping.load()) break;
    if (*ready) continue;
    timer->expires_after(std::chrono::seconds(15));
    auto [ec] = co_await timer->async_wait(use_tuple);
    if (!ec) co_await write_piece(": keep-alive\n\n", chunked);
  }
  event_timer_.reset();
  if (chunked) {
    stream_.expires_after(server_->options.write_timeout);
    auto [lec, ln] = co_await asio::async_write(stream_, http::make_chunk_last(), use_tuple);
    if (lec) throw boost::system::system_error(lec, "write last chunk");
  }
}

void Session::record(const api::Request& req, const api::Response& resp, Clock::time_point t0) {
  if (!server_->observer) return;
  RequestRecord r;
  r.request_id = req.request_id;
  r.method = api::method_name(req.method);
  r.path = std::string_view(req.target).substr(0, req.target.find('?'));
  r.route = resp.route;
  r.status = resp.status;
  r.duration_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.remote = remote_;
  server_->observer(r);
}

asio::awaitable<void> HttpServer::Impl::accept_loop() {
  auto self = shared_from_this();
  for (;;) {
    auto [ec, socket] = co_await acceptor.async_accept(asio::make_strand(io), use_tuple);
    if (stopping.load() || !acceptor.is_open()) co_return;
    if (ec) {
      log->warn("http accept: {}", ec.message());
      if (ec == asio::error::no_descriptors || ec == asio::error::no_buffer_space || ec == asio::error::no_memory ||
          ec.value() == ENFILE) {
        // Out of descriptors or memory: back off instead of spinning.
        asio::steady_timer t(acceptor.get_executor(), std::chrono::milliseconds(100));
        co_await t.async_wait(use_tuple);
      }
      continue;
    }
    boost::system::error_code opt_ec;
    socket.set_option(tcp::no_delay(true), opt_ec);
    auto session = std::make_shared<Session>(std::move(socket), self);
    add(session);
    auto executor = session->executor();
    asio::co_spawn(executor, session->run(session), log_failure(log, "http session"));
  }
}

HttpServer::HttpServer(IoRuntime& io, const api::Router& router, HttpServerOptions options, RequestObserver observer,
                       std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_shared<Impl>(io, router, std::move(options), std::move(observer), std::move(log))) {}

HttpServer::~HttpServer() {
  impl_->handlers.stop();
  impl_->handlers.join();
}

std::uint16_t HttpServer::start() {
  auto& a = impl_->acceptor;
  const auto port = listen_on(a, impl_->options.address, impl_->options.port);
  asio::co_spawn(a.get_executor(), impl_->accept_loop(), log_failure(impl_->log, "http listener"));
  return port;
}

void HttpServer::shutdown(std::chrono::milliseconds grace, std::function<void(bool)> done) {
  auto impl = impl_;
  impl->stopping = true;
  asio::dispatch(impl->acceptor.get_executor(), [impl] {
    boost::system::error_code ec;
    impl->acceptor.close(ec);
  });
  std::vector<std::shared_ptr<Session>> live;
  {
    std::lock_guard lock(impl->sessions_mutex);
    for (auto& [p, w] : impl->sessions) {
      if (auto s = w.lock()) live.push_back(std::move(s));
    }
  }
  for (auto& s : live) s->begin_close();
  const auto deadline = Clock::now() + grace;
  asio::co_spawn(
      impl->io,
      [impl, deadline, done = std::move(done)]() -> asio::awaitable<void> {
        asio::steady_timer timer(co_await asio::this_coro::executor);
        const auto sessions_left = [&impl] {
          std::vector<std::shared_ptr<Session>> left;
          std::lock_guard lock(impl->sessions_mutex);
          for (auto& [p, w] : impl->sessions) {
            if (auto s = w.lock()) left.push_back(std::move(s));
          }
          return left;
        };
        bool clean = true;
        // After the grace period, cut what is left; closed sessions unwind at once
        // (a handler already running finishes first), so the second wait is short.
        const auto hard_deadline = deadline + std::chrono::seconds(5);
        try {
          for (;;) {
            auto left = sessions_left();
            if (left.empty()) break;
            const auto now = Clock::now();
            if (now >= hard_deadline) break;
            if (now >= deadline) {
              clean = false;
              for (auto& s : left) s->force_close();
            } else {
              // Again each round: a connection accepted just before the acceptor
              // closed may have joined since.
              for (auto& s : left) s->begin_close();
            }
            timer.expires_after(std::chrono::milliseconds(20));
            co_await timer.async_wait(use_tuple);
          }
        } catch (...) {
          clean = false;
        }
        done(clean);
      },
      asio::detached);
}

}  // namespace rotary::net

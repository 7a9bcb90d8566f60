#include "server/net/http_session.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>

#include <array>
#include <optional>
#include <random>

#include "server/api/problem.hpp"
#include "server/net/asio_support.hpp"
#include "server/net/websocket_session.hpp"

namespace rotary::net {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

std::string random_hex8() {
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

// A client that goes away mid-response (a watcher closing its event stream, a
// download cancelled), or the server cancelling at shutdown, is ordinary.
bool ordinary_end(const boost::system::error_code& ec) {
  return ec == asio::error::broken_pipe || ec == asio::error::connection_reset || ec == asio::error::eof ||
         ec == asio::error::operation_aborted;
}

// One request as it was read: what the handler gets, and what decides the answer's
// framing. `early` is an answer the handler never sees (a malformed, refused or
// oversized request); `early_keep` whether the connection survives it.
struct Exchange {
  api::Request req;
  Clock::time_point t0{};
  bool keep_alive_requested = false;
  std::optional<api::Response> early;
  bool early_keep = false;
};

class Session final : public Connection, public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, std::string peer, std::shared_ptr<HttpContext> ctx)
      : stream_(std::move(socket)), peer_(std::move(peer)), ctx_(std::move(ctx)) {}

  asio::any_io_executor executor() override { return stream_.get_executor(); }
  asio::awaitable<void> run() override;
  // Closes now if waiting for a request, else after the one under way; an event
  // stream or a WebSocket ends at once.
  void request_close() override {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      self->closing_ = true;
      if (self->idle_) self->stream_.close();
      if (self->event_timer_) self->event_timer_->cancel();
    });
  }

 private:
  asio::awaitable<bool> serve_one(bool first);
  asio::awaitable<bool> wait_for_request(bool first);
  asio::awaitable<bool> read_request(Exchange& x);
  asio::awaitable<bool> read_body(http::request_parser<http::empty_body>& head, std::size_t limit, Exchange& x);
  asio::awaitable<bool> respond(Exchange& x);
  asio::awaitable<void> linger();

  template <class Body>
  http::response<Body> response_head(const api::Response& resp, const std::string& request_id) const;
  // Moves the body out of `resp`.
  asio::awaitable<void> write(api::Response& resp, bool keep_alive, const std::string& request_id);
  asio::awaitable<void> write_streamed(const api::Response& resp, bool keep_alive, const std::string& request_id);
  asio::awaitable<void> write_events(const api::Response& resp, const std::string& request_id);
  asio::awaitable<bool> write_head(http::response<http::empty_body>& out);
  asio::awaitable<void> write_piece(std::string_view piece, bool chunked);
  asio::awaitable<void> write_last_chunk();
  void record(const api::Request& req, const api::Response& resp, Clock::time_point t0);

  beast::tcp_stream stream_;
  std::string peer_;
  std::shared_ptr<HttpContext> ctx_;
  beast::flat_buffer buffer_;
  bool idle_ = false;
  bool closing_ = false;
  unsigned version_ = 11;                            // of the request being answered
  bool head_ = false;                                // answering HEAD: headers only
  std::shared_ptr<asio::steady_timer> event_timer_;  // while serving an event stream or a WebSocket
};

asio::awaitable<void> Session::run() {
  auto self = shared_from_this();  // alive for as long as this frame lives
  try {
    for (bool first = true;; first = false) {
      if (!co_await serve_one(first)) break;
    }
    co_await linger();
  } catch (const boost::system::system_error& e) {
    if (ordinary_end(e.code())) {
      ctx_->log->debug("http session {}: {}", peer_, e.what());
    } else {
      ctx_->log->warn("http session {}: {}", peer_, e.what());
    }
  } catch (const std::exception& e) {
    ctx_->log->warn("http session {}: {}", peer_, e.what());
  }
  stream_.close();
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
  if (!co_await wait_for_request(first)) co_return false;
  Exchange x;
  if (!co_await read_request(x)) co_return false;
  if (x.early) {
    co_await write(*x.early, x.early_keep, x.req.request_id);
    record(x.req, *x.early, x.t0);
    co_return x.early_keep;
  }
  co_return co_await respond(x);
}

// Until the first bytes of a request: the idle timeout, or the header timeout on a
// new connection. False when none came (timeout, client gone, closing).
asio::awaitable<bool> Session::wait_for_request(bool first) {
  if (buffer_.size() > 0) co_return true;  // pipelined: already here
  if (closing_) co_return false;
  const auto& opt = ctx_->options;
  idle_ = true;
  stream_.expires_after(first ? opt.header_timeout : opt.idle_timeout);
  auto [ec, n] = co_await stream_.async_read_some(buffer_.prepare(8192), use_tuple);
  idle_ = false;
  if (ec) co_return false;
  buffer_.commit(n);
  co_return true;
}

// The header, the route's preflight (authentication, body limits) and the body.
// False when the connection broke mid-request; an answer the handler must not see is
// left in x.early.
asio::awaitable<bool> Session::read_request(Exchange& x) {
  const auto& opt = ctx_->options;
  stream_.expires_after(opt.header_timeout);
  http::request_parser<http::empty_body> head_parser;
  head_parser.header_limit(static_cast<std::uint32_t>(opt.header_limit_bytes));
  // The route decides the body limit (preflight); Beast's default would refuse a
  // declared length over 1 MiB while still reading the header, as a parse error.
  head_parser.body_limit(boost::none);
  auto [hec, hn] = co_await http::async_read_header(stream_, buffer_, head_parser, use_tuple);
  x.t0 = Clock::now();
  x.req.request_id = ctx_->next_request_id();
  if (hec) {
    if (hec == beast::error::timeout || hec == asio::error::eof || hec == asio::error::connection_reset ||
        hec == asio::error::operation_aborted) {
      co_return false;
    }
    x.early =
        hec == http::error::header_limit
            ? api::problem_response(431, "headers-too-large", "Request header fields too large",
                                    "the request header exceeds " + std::to_string(opt.header_limit_bytes) + " bytes")
            : api::problem_response(400, "bad-request", "Bad request", "malformed HTTP request: " + hec.message());
    co_return true;
  }
  const auto& head = head_parser.get();
  x.req.method = api::method_from_name(head.method_string());
  version_ = head.version() < 11 ? 10 : 11;
  head_ = x.req.method == api::Method::head;
  x.req.target = std::string(head.target());
  for (const auto& f : head) x.req.headers.push_back({lower(f.name_string()), std::string(f.value())});
  if (auto id = x.req.header("x-request-id"); id && acceptable_request_id(*id)) x.req.request_id = std::string(*id);
  x.keep_alive_requested = head.keep_alive();
  const bool has_body = head_parser.content_length().value_or(0) > 0 || head_parser.chunked();
  x.req.body_expected = has_body;
  api::Preflight pre = ctx_->router.preflight(x.req);
  if (pre.reject) {
    // The body, if any, is left unread: the connection must close after the answer.
    x.early = std::move(*pre.reject);
    x.early_keep = x.keep_alive_requested && !has_body && !closing_;
    co_return true;
  }
  if (!has_body) co_return true;
  co_return co_await read_body(head_parser, pre.body_limit, x);
}

asio::awaitable<bool> Session::read_body(http::request_parser<http::empty_body>& head, std::size_t limit, Exchange& x) {
  const auto& opt = ctx_->options;
  if (const auto expect = x.req.header("expect"); expect && lower(*expect) == "100-continue") {
    http::response<http::empty_body> cont{http::status::continue_, head.get().version()};
    stream_.expires_after(opt.write_timeout);
    auto [cec, cn] = co_await http::async_write(stream_, cont, use_tuple);
    if (cec) co_return false;
  }
  http::request_parser<http::string_body> body_parser{std::move(head)};
  body_parser.body_limit(limit);
  stream_.expires_after(opt.body_timeout);
  auto [bec, bn] = co_await http::async_read(stream_, buffer_, body_parser, use_tuple);
  if (bec == http::error::body_limit) {
    x.early = api::problem_response(413, "payload-too-large", "Payload too large",
                                    "the body exceeds the limit of " + std::to_string(limit) + " bytes on this route");
    co_return true;
  }
  if (bec) co_return false;
  x.req.body = std::move(body_parser.get().body());
  co_return true;
}

// The handler's answer, written whole, streamed or as events.
asio::awaitable<bool> Session::respond(Exchange& x) {
  // Handlers block on SQLite: run them on the handler pool, then resume on our strand.
  auto handle = [&]() -> asio::awaitable<api::Response> {
    try {
      co_return ctx_->router.handle(x.req);
    } catch (const std::exception& e) {
      ctx_->log->error("request {}: unhandled: {}", x.req.request_id, e.what());
      co_return api::problem_response(500, "internal", "Internal error", "an internal error occurred");
    }
  };
  api::Response resp = co_await asio::co_spawn(ctx_->handlers, std::move(handle), asio::use_awaitable);
  bool keep = x.keep_alive_requested && !closing_ && !ctx_->stopping.load();
  if (resp.socket) {
    co_await serve_websocket(stream_, x.req, resp.socket, *ctx_, {closing_, event_timer_});
    keep = false;
  } else if (resp.events) {
    co_await write_events(resp, x.req.request_id);
    keep = false;
  } else if (resp.stream) {
    co_await write_streamed(resp, keep, x.req.request_id);
    if (version_ < 11) keep = false;  // the body ended with the connection
  } else {
    co_await write(resp, keep, x.req.request_id);
  }
  record(x.req, resp, x.t0);
  co_return keep;
}

// The status line and headers every answer has, whatever its body.
template <class Body>
http::response<Body> Session::response_head(const api::Response& resp, const std::string& request_id) const {
  http::response<Body> out{static_cast<http::status>(resp.status), version_};
  out.set(http::field::server, "rotaryd");
  out.set("x-request-id", request_id);
  if (!resp.content_type.empty()) out.set(http::field::content_type, resp.content_type);
  for (const auto& h : resp.headers) out.set(h.name, h.value);
  return out;
}

asio::awaitable<void> Session::write(api::Response& resp, bool keep_alive, const std::string& request_id) {
  auto out = response_head<http::string_body>(resp, request_id);
  out.keep_alive(keep_alive);
  if (head_) {
    // The length the GET would have, and no body: the next response must not be
    // mistaken for one.
    out.content_length(resp.body.size());
  } else {
    out.body() = std::move(resp.body);
    out.prepare_payload();
  }
  stream_.expires_after(ctx_->options.write_timeout);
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
  auto out = response_head<http::empty_body>(resp, request_id);
  out.keep_alive(keep_alive && chunked);
  out.chunked(chunked);
  if (!co_await write_head(out)) co_return;
  std::string chunk;
  for (bool more = true; more;) {
    chunk.clear();
    // The producer reads the database: on a pool of its own, not the handlers'.
    auto produce = [&]() -> asio::awaitable<bool> { co_return resp.stream(chunk); };
    more = co_await asio::co_spawn(ctx_->streams, std::move(produce), asio::use_awaitable);
    if (!chunk.empty()) co_await write_piece(chunk, chunked);
  }
  if (chunked) co_await write_last_chunk();
}

// The head of a response whose body follows in pieces; false for HEAD, which has none.
asio::awaitable<bool> Session::write_head(http::response<http::empty_body>& out) {
  http::response_serializer<http::empty_body> sr{out};
  stream_.expires_after(ctx_->options.write_timeout);
  auto [ec, n] = co_await http::async_write_header(stream_, sr, use_tuple);
  if (ec) throw boost::system::system_error(ec, "write header");
  co_return !head_;
}

asio::awaitable<void> Session::write_piece(std::string_view piece, bool chunked) {
  stream_.expires_after(ctx_->options.write_timeout);
  boost::system::error_code ec;
  if (chunked) {
    std::tie(ec, std::ignore) = co_await asio::async_write(stream_, http::make_chunk(asio::buffer(piece)), use_tuple);
  } else {
    std::tie(ec, std::ignore) = co_await asio::async_write(stream_, asio::buffer(piece), use_tuple);
  }
  if (ec) throw boost::system::system_error(ec, "write");
}

asio::awaitable<void> Session::write_last_chunk() {
  stream_.expires_after(ctx_->options.write_timeout);
  auto [ec, n] = co_await asio::async_write(stream_, http::make_chunk_last(), use_tuple);
  if (ec) throw boost::system::system_error(ec, "write last chunk");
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
  auto out = response_head<http::empty_body>(resp, request_id);
  out.keep_alive(false);
  out.chunked(chunked);
  if (!co_await write_head(out)) co_return;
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
    if (!live || closing_ || ctx_->stopping.load()) break;
    if (*ready) continue;
    timer->expires_after(std::chrono::seconds(15));
    auto [ec] = co_await timer->async_wait(use_tuple);
    if (!ec) co_await write_piece(": keep-alive\n\n", chunked);
  }
  event_timer_.reset();
  if (chunked) co_await write_last_chunk();
}

void Session::record(const api::Request& req, const api::Response& resp, Clock::time_point t0) {
  if (!ctx_->observer) return;
  RequestRecord r;
  r.request_id = req.request_id;
  r.method = api::method_name(req.method);
  r.path = std::string_view(req.target).substr(0, req.target.find('?'));
  r.route = resp.route;
  r.status = resp.status;
  r.duration_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.remote = peer_;
  ctx_->observer(r);
}

}  // namespace

HttpContext::HttpContext(const api::Router& r, HttpServerOptions o, RequestObserver obs,
                         std::shared_ptr<spdlog::logger> l)
    : router(r),
      options(std::move(o)),
      observer(std::move(obs)),
      log(std::move(l)),
      handlers(static_cast<std::size_t>(options.handler_threads)),
      streams(static_cast<std::size_t>(std::max(1, options.stream_threads))),
      id_prefix_(random_hex8()) {}

std::string HttpContext::next_request_id() { return id_prefix_ + "-" + std::to_string(++request_counter_); }

std::shared_ptr<Connection> make_http_session(tcp::socket socket, std::string peer,
                                              std::shared_ptr<HttpContext> context) {
  return std::make_shared<Session>(std::move(socket), std::move(peer), std::move(context));
}

}  // namespace rotary::net

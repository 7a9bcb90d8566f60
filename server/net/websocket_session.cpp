#include "server/net/websocket_session.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/experimental/awaitable_operators.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/websocket.hpp>

#include <vector>

#include "server/net/asio_support.hpp"

namespace rotary::net {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using Socket = websocket::stream<beast::tcp_stream&>;

namespace {

// The handshake request as Beast wants it, rebuilt from the plain one the router saw.
http::request<http::empty_body> handshake_request(const api::Request& req) {
  http::request<http::empty_body> out{http::verb::get, req.target, 11};
  for (const auto& h : req.headers) out.insert(h.name, h.value);
  return out;
}

// The peer is told once, whichever side ends first; when the reading side ends (the
// client closed or is gone), the writing side is woken to end too.
struct CloseOnce {
  api::SocketPeer& peer;
  asio::steady_timer& wake;
  bool done = false;
  bool reader_gone = false;
  void operator()(api::SocketClose why) {
    if (done) return;
    done = true;
    peer.on_close(why);
  }
};

asio::awaitable<void> read_loop(Socket& ws, api::SocketPeer& peer, CloseOnce& close) {
  beast::flat_buffer buffer;
  for (;;) {
    auto [ec, n] = co_await ws.async_read(buffer, use_tuple);
    if (ec) {
      // A message over the limit is the client's doing: Beast has closed with 1009.
      const bool closed = ec == websocket::error::closed || ec == websocket::error::message_too_big;
      close(closed ? api::SocketClose::client_closed : api::SocketClose::vanished);
      close.reader_gone = true;
      close.wake.cancel();
      co_return;
    }
    const auto data = buffer.cdata();
    peer.on_message(std::string_view(static_cast<const char*>(data.data()), data.size()));
    buffer.consume(n);
  }
}

asio::awaitable<void> write_loop(Socket& ws, api::SocketPeer& peer, CloseOnce& close, asio::steady_timer& wake,
                                 bool& ready, HttpContext& ctx, const bool& closing) {
  std::vector<std::string> out;
  bool told_stopping = false;
  for (;;) {
    ready = false;
    out.clear();
    const bool live = peer.next(out);
    for (const auto& m : out) {
      if (close.reader_gone) co_return;
      auto [ec, n] = co_await ws.async_write(asio::buffer(m), use_tuple);
      if (ec) {
        close(api::SocketClose::vanished);
        co_return;  // the read fails too once the socket is gone
      }
    }
    if (close.reader_gone) co_return;  // the client closed or is gone: nothing to write to
    if (!live) {
      // The client may be gone already: nothing more to tell it either way.
      (void)co_await ws.async_close(websocket::close_code::normal, use_tuple);
      co_return;
    }
    if ((closing || ctx.stopping.load()) && !told_stopping) {
      told_stopping = true;
      close(api::SocketClose::server_stopping);  // the peer ends: its last messages, then false
      continue;
    }
    if (ready) continue;
    // Told to stop, the peer has a moment to give its last messages; then the socket closes.
    wake.expires_after(told_stopping ? std::chrono::seconds(2) : std::chrono::seconds(30));
    auto [ec] = co_await wake.async_wait(use_tuple);
    if (told_stopping && !ec) {
      (void)co_await ws.async_close(websocket::close_code::going_away, use_tuple);
      co_return;
    }
  }
}

}  // namespace

asio::awaitable<void> serve_websocket(beast::tcp_stream& stream, const api::Request& req,
                                      std::shared_ptr<api::SocketPeer> peer, HttpContext& ctx,
                                      WebSocketControl control) {
  auto wake = std::make_shared<asio::steady_timer>(stream.get_executor());
  CloseOnce close{*peer, *wake};
  Socket ws(stream);
  // A small send buffer: what a slow client has not taken waits in the peer, which
  // keeps only the newest state frame, not in the kernel (by default it grows to
  // megabytes: minutes of frames). 4 KiB (the kernel doubles it) is still ~0.3 s of
  // state frames at 60 Hz, ample for a link that keeps up.
  boost::system::error_code sec;
  stream.socket().set_option(asio::socket_base::send_buffer_size(4096), sec);
  // The WebSocket's own timeouts: a handshake, and a client that stops answering the
  // pings sent after half the idle time is gone at the idle time.
  stream.expires_never();
  const auto& o = ctx.options;
  ws.set_option(websocket::stream_base::timeout{o.websocket_handshake_timeout, o.websocket_idle_timeout, true});
  ws.set_option(websocket::stream_base::decorator([id = req.request_id](websocket::response_type& res) {
    res.set(http::field::server, "rotaryd");
    res.set("x-request-id", id);
  }));
  ws.read_message_max(o.websocket_message_limit_bytes);
  ws.text(true);
  auto [aec] = co_await ws.async_accept(handshake_request(req), use_tuple);
  if (aec) {
    ctx.log->debug("websocket {}: handshake failed: {}", req.target, aec.message());
    close(api::SocketClose::vanished);
    co_return;
  }
  peer->on_open();
  control.wake = wake;
  // The waker runs on the peer's thread (the trainer's stepping thread): it only
  // posts to our strand, where it notes that messages are ready and ends the wait.
  auto ready = std::make_shared<bool>(false);
  peer->on_ready([weak = std::weak_ptr(wake), ready, exec = stream.get_executor()] {
    asio::post(exec, [weak, ready] {
      *ready = true;
      if (auto t = weak.lock()) t->cancel();
    });
  });
  using namespace asio::experimental::awaitable_operators;
  co_await (read_loop(ws, *peer, close) && write_loop(ws, *peer, close, *wake, *ready, ctx, control.closing));
  peer->on_ready([] {});
  control.wake.reset();
}

}  // namespace rotary::net

#pragma once
// A request upgraded to a WebSocket (private to server/net: it includes Beast): the
// handshake on the HTTP session's own stream, then the peer's messages written as
// they come (a slow client gets what the peer has when the last write is done: the
// peer conflates) and the client's handed to it, Beast's pings finding a client
// that has gone.
#include <boost/asio/awaitable.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/tcp_stream.hpp>

#include <memory>

#include "server/api/http_types.hpp"
#include "server/net/http_session.hpp"

namespace rotary::net {

// Stop flags the HTTP session owns; `wake` is set while serving, so that the session's
// request_close() can end the wait for the peer's next messages.
struct WebSocketControl {
  const bool& closing;
  std::shared_ptr<boost::asio::steady_timer>& wake;
};

boost::asio::awaitable<void> serve_websocket(boost::beast::tcp_stream& stream, const api::Request& req,
                                             std::shared_ptr<api::SocketPeer> peer, HttpContext& ctx,
                                             WebSocketControl control);

}  // namespace rotary::net

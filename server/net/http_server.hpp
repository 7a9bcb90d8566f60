#pragma once
// The HTTP/1.1 front end: a listener that accepts and a session per connection that
// owns its stream, reads a request, has the router answer it on the handler pool
// (never on an io thread) and writes the response. Header, idle, body and write
// timeouts, body limits per route, a connection limit, keep-alive, TCP_NODELAY,
// graceful shutdown.
#include <spdlog/fwd.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "server/api/router.hpp"
#include "server/net/io_runtime.hpp"
#include "server/net/listen_options.hpp"

namespace rotary::net {

struct HttpServerOptions {
  // Event streams count as connections: well under the usual 1024 descriptors a
  // process may open.
  ListenOptions listen{"127.0.0.1", 8080, 512};
  std::chrono::milliseconds header_timeout{10'000};
  std::chrono::milliseconds idle_timeout{60'000};
  std::chrono::milliseconds body_timeout{120'000};
  std::chrono::milliseconds write_timeout{60'000};
  int handler_threads = 4;  // blocking handlers (SQLite) run here, not on io threads
  int stream_threads = 2;   // the pieces of streamed bodies (exports)
  std::size_t header_limit_bytes = 16 * 1024;
  // WebSockets (trainer sessions): a client that answers no ping for this long is
  // gone (pings go out at half of it), and a message over the limit closes (1009).
  std::chrono::milliseconds websocket_idle_timeout{4'000};
  std::chrono::milliseconds websocket_handshake_timeout{10'000};
  std::size_t websocket_message_limit_bytes = 64 * 1024;
};

// One answered request, for the access log and the metrics. Views into the
// session's own data, valid during the observer call.
struct RequestRecord {
  std::string_view request_id;
  std::string_view method;
  std::string_view path;   // the target as sent, without the query
  std::string_view route;  // the matched pattern, or "" if none
  int status = 0;
  double duration_s = 0.0;  // from the complete header to the last byte written
  std::string_view remote;
};
using RequestObserver = std::function<void(const RequestRecord&)>;

class HttpServer {
 public:
  HttpServer(IoRuntime& io, const api::Router& router, HttpServerOptions options, RequestObserver observer,
             std::shared_ptr<spdlog::logger> log);
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;
  ~HttpServer();

  // Binds and starts accepting; returns the port actually bound. Throws on failure.
  std::uint16_t start();
  // Stops accepting, closes idle connections, lets requests in flight finish and
  // then calls done(true); after `grace`, closes what is left and calls done(false).
  void shutdown(std::chrono::milliseconds grace, std::function<void(bool clean)> done);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotary::net

#pragma once
// One HTTP/1.1 connection (private to server/net: it includes Asio and Beast): it
// reads a request, has the router answer it on the handler pool (never on an io
// thread), writes the response — whole, streamed in chunks, or as server-sent
// events — and goes round again while the connection is kept alive.
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/thread_pool.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "server/api/router.hpp"
#include "server/net/http_server.hpp"
#include "server/net/listener.hpp"

namespace rotary::net {

// What the sessions of one server share.
struct HttpContext {
  HttpContext(const api::Router& r, HttpServerOptions o, RequestObserver obs, std::shared_ptr<spdlog::logger> l);

  const api::Router& router;
  HttpServerOptions options;
  RequestObserver observer;
  std::shared_ptr<spdlog::logger> log;
  boost::asio::thread_pool handlers;  // blocking handlers (SQLite) run here
  // The pieces of streamed bodies (exports) are made here, so that a crowd of
  // downloads never queues health checks and small reads behind it.
  boost::asio::thread_pool streams;
  std::atomic<bool> stopping{false};  // no more keep-alive once set

  // "<8 random hex digits>-<n>", unless the client sent an acceptable X-Request-Id.
  std::string next_request_id();

 private:
  std::string id_prefix_;
  std::atomic<std::uint64_t> request_counter_{0};
};

std::shared_ptr<Connection> make_http_session(boost::asio::ip::tcp::socket socket, std::string peer,
                                              std::shared_ptr<HttpContext> context);

}  // namespace rotary::net

#pragma once
// What the HTTP and the rig listeners share. Private to server/net: it includes Asio.
#include <spdlog/spdlog.h>

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/use_awaitable.hpp>

#include <cstdint>
#include <exception>
#include <memory>
#include <string>

namespace rotary::net {

// Completions as (error_code, results...) tuples: errors are values to look at, not
// exceptions, where a socket's errors are ordinary.
inline constexpr auto use_tuple = boost::asio::as_tuple(boost::asio::use_awaitable);

// The completion of a coroutine that nobody awaits: what it threw is logged, never
// rethrown into the io_context (which would end the thread running it).
inline auto log_failure(std::shared_ptr<spdlog::logger> log, const char* what) {
  return [log = std::move(log), what](const std::exception_ptr& e) {
    if (!e) return;
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& ex) {
      log->error("{} ended with: {}", what, ex.what());
    } catch (...) {
      log->error("{} ended with an unknown exception", what);
    }
  };
}

// Opens, binds and listens; returns the port bound (for port 0, the one chosen).
inline std::uint16_t listen_on(boost::asio::ip::tcp::acceptor& a, const std::string& address, std::uint16_t port) {
  namespace asio = boost::asio;
  const asio::ip::tcp::endpoint ep(asio::ip::make_address(address), port);
  a.open(ep.protocol());
  a.set_option(asio::socket_base::reuse_address(true));
  a.bind(ep);
  a.listen(asio::socket_base::max_listen_connections);
  return a.local_endpoint().port();
}

}  // namespace rotary::net

#pragma once
// Where a server listens and how many connections it takes: what the HTTP and the
// rig ports have in common (the listener itself is in listener.hpp, with Asio).
#include <cstddef>
#include <cstdint>
#include <string>

namespace rotary::net {

struct ListenOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 0;  // 0 picks a free port
  // Beyond this many open connections a new one is closed at once.
  std::size_t max_connections = 64;
};

}  // namespace rotary::net

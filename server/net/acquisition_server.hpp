#pragma once
// The rig side of rotaryd: a TCP listener for the stream protocol. Each connection
// owns an IngestSession; the decoding and storing of what arrives runs on a small
// pool of its own (storing a point waits for SQLite), never on an io thread, and the
// connection reads nothing more until it is done: a fast rig is slowed down by TCP,
// not buffered without bound.
//
// Every edge is bounded. A connection must prove a registered rig's secret within
// `hello_timeout` of connecting, however it trickles its bytes; until then it holds
// one of `max_pending` places, the oldest of which is given up for a newcomer, so
// connections that never authenticate cannot lock real rigs out. Only authenticated
// rigs hold the `listen.max_connections` slots. In the middle of a frame or a point
// a rig must keep up `min_rate_bytes_s` over each `rate_window`. Open points are
// capped per connection and in all (an error frame says which).
#include <spdlog/fwd.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "server/net/io_runtime.hpp"
#include "server/net/listen_options.hpp"
#include "server/runs/ingest_session.hpp"

namespace rotary::net {

// A rig connection as the audit log keeps it: every authenticated session when it
// ends, and connections refused at the handshake (rate-limited).
struct RigSessionAudit {
  std::string rig_id;  // as the hello said; empty without one
  std::string peer;
  bool authenticated = false;
  std::string reason;  // why it ended
  std::uint32_t points_acknowledged = 0;
  std::uint64_t samples = 0;
  double seconds = 0.0;
  std::uint64_t refusals_not_audited = 0;  // refused connections left out of the log since the last entry
};

struct AcquisitionServerOptions {
  ListenOptions listen{"127.0.0.1", 9090, 64};  // max_connections: authenticated rigs at once
  std::size_t max_pending = 16;                 // connections that have not authenticated yet
  std::chrono::milliseconds hello_timeout{5'000};
  std::chrono::milliseconds idle_timeout{120'000};  // a rig between points sends nothing for a while
  std::chrono::milliseconds write_timeout{30'000};
  // The slowest balance a run may ask for (10 Hz) sends 320 B/s with its tunnel
  // records; a 1 kHz one 32 kB/s. A trickle of bytes mid-frame is far below either.
  std::size_t min_rate_bytes_s = 256;
  std::chrono::milliseconds rate_window{10'000};
  std::size_t max_point_bytes = std::size_t{64} << 20;
  std::size_t max_open_point_bytes = std::size_t{512} << 20;  // all connections' open points
  std::size_t audited_refusals_per_minute = 30;
  int ingest_threads = 2;
  std::string server_name = "rotaryd";
  std::function<void(const RigSessionAudit&)> audit;  // called on the ingest pool; may be empty
};

class AcquisitionServer {
 public:
  AcquisitionServer(IoRuntime& io, runs::PointSink& sink, runs::RigKeys& keys, AcquisitionServerOptions options,
                    std::shared_ptr<spdlog::logger> log);
  AcquisitionServer(const AcquisitionServer&) = delete;
  AcquisitionServer& operator=(const AcquisitionServer&) = delete;
  ~AcquisitionServer();

  std::uint16_t start();
  // Stops accepting and closes every rig connection (unacknowledged points are dropped;
  // the rig sends them again when it reconnects); a point being stored is stored first.
  void shutdown();
  // Waits for what the ingest pool still has to do (the audits of sessions that have
  // ended): after shutdown, once the io threads have stopped, before the store stops.
  void drain();

  [[nodiscard]] std::size_t authenticated_rigs() const;
  [[nodiscard]] std::size_t open_point_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotary::net

#pragma once
// The rig side of rotaryd: a TCP listener for the stream protocol. Each connection
// owns an IngestSession; the decoding and storing of what arrives runs on a small
// pool of its own (storing a point waits for SQLite), never on an io thread, and the
// connection reads nothing more until it is done: a fast rig is slowed down by TCP,
// not buffered without bound.
#include <spdlog/fwd.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "server/net/io_runtime.hpp"
#include "server/net/listen_options.hpp"
#include "server/runs/ingest_session.hpp"

namespace rotary::net {

struct AcquisitionServerOptions {
  ListenOptions listen{"127.0.0.1", 9090, 64};
  std::chrono::milliseconds idle_timeout{120'000};  // a rig between points sends nothing for a while
  std::chrono::milliseconds write_timeout{30'000};
  int ingest_threads = 2;
  std::string server_name = "rotaryd";
};

class AcquisitionServer {
 public:
  AcquisitionServer(IoRuntime& io, runs::PointSink& sink, AcquisitionServerOptions options,
                    std::shared_ptr<spdlog::logger> log);
  AcquisitionServer(const AcquisitionServer&) = delete;
  AcquisitionServer& operator=(const AcquisitionServer&) = delete;
  ~AcquisitionServer();

  std::uint16_t start();
  // Stops accepting and closes every rig connection (unacknowledged points are dropped;
  // the rig sends them again when it reconnects); a point being stored is stored first.
  void shutdown();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotary::net

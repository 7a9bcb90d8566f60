#pragma once
// One rig connection's side of the stream protocol, with no socket: bytes in,
// replies out. It checks the order of frames (hello first; blocks of the point that
// was begun, in sequence), buffers a point until its end, hands it to the sink, and
// acknowledges it once the sink says it is durable. Resent points and blocks are
// idempotent: a point already stored is acknowledged again without being stored
// twice, a block already received is ignored. Any violation ends the connection with
// an error frame and a reason for the log.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "acquisition/protocol.hpp"
#include "server/runs/reduction_stage.hpp"

namespace rotary::runs {

// Where points go: the run manager, or a test double.
class PointSink {
 public:
  struct Admission {
    enum class Kind { accept, already_stored, refuse } kind = Kind::accept;
    acquisition::ErrorCode code = acquisition::ErrorCode::internal;  // refuse
    std::string message;                                             // refuse
    std::uint64_t test_point_id = 0;                                 // already_stored
  };
  virtual ~PointSink() = default;
  virtual Admission admit(const std::string& rig_id, const acquisition::PointBegin& begin) = 0;
  // Stores the point durably, or throws; the answer is the acknowledgement to send.
  virtual acquisition::Ack complete(const std::string& rig_id, CompletedPoint&& point) = 0;
};

inline constexpr std::uint64_t max_point_samples = 8u << 20;  // 256 MiB of samples: far beyond any real point

class IngestSession {
 public:
  IngestSession(PointSink& sink, std::string peer, std::string server_name);

  struct Output {
    std::vector<std::uint8_t> reply;  // frames to send back, in order
    bool close = false;               // after sending `reply`
    std::string reason;               // why the connection ends (for the log)
    std::uint32_t points_acknowledged = 0;
  };
  Output feed(std::span<const std::uint8_t> bytes);

  [[nodiscard]] const std::string& rig_id() const { return rig_id_; }
  [[nodiscard]] const std::string& peer() const { return peer_; }
  [[nodiscard]] std::uint64_t samples_received() const { return samples_; }

 private:
  void handle(acquisition::Frame&& f, Output& out);
  void on_begin(const acquisition::PointBegin& b, Output& out);
  void on_block(acquisition::SampleBlock&& b);
  void on_tunnel(const acquisition::Tunnel& t);
  void on_end(const acquisition::PointEnd& e, Output& out);
  void fail(acquisition::ErrorCode code, const std::string& message, Output& out);
  void check_current(std::uint64_t run, std::uint32_t point, const char* frame) const;

  PointSink& sink_;
  std::string peer_;
  std::string server_name_;
  acquisition::Decoder decoder_;
  std::string rig_id_;
  bool greeted_ = false;
  bool failed_ = false;
  struct Current {
    CompletedPoint point;
    bool already_stored = false;
    std::uint64_t test_point_id = 0;
    std::uint32_t next_block = 0;
    std::uint64_t samples = 0;
  };
  std::optional<Current> current_;
  std::uint64_t samples_ = 0;
};

}  // namespace rotary::runs

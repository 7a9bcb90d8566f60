#pragma once
// One rig connection's side of the stream protocol, with no socket: bytes in,
// replies out. It checks the order of frames (hello, then the rig's proof of its
// secret, then blocks of the point that was begun, in sequence), buffers a point
// until its end within its memory caps, hands it to the sink, and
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
#include "acquisition/rig_auth.hpp"
#include "server/runs/open_point_budget.hpp"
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

// The rigs' stored keys (rig_auth.hpp): the run manager's store, or a test double.
class RigKeys {
 public:
  virtual ~RigKeys() = default;
  // nullopt: no such rig, or it has no secret yet.
  virtual std::optional<acquisition::Digest> stored_key(const std::string& rig_id) = 0;
};

struct IngestSessionOptions {
  std::string peer;
  std::string server_name = "rotaryd";
  // Who checks the rig's proof. Null only for rotaryd's own simulated rig, which is
  // in the process and proves nothing; every TCP connection has keys.
  RigKeys* keys = nullptr;
  // An open point's samples and tunnel records, at most: 64 MiB is half an hour of
  // a 1 kHz balance, far beyond any real point.
  std::size_t max_point_bytes = std::size_t{64} << 20;
  OpenPointBudget* budget = nullptr;  // shared by every connection; null: no total cap
};

class IngestSession {
 public:
  IngestSession(PointSink& sink, IngestSessionOptions options);
  ~IngestSession();
  IngestSession(const IngestSession&) = delete;
  IngestSession& operator=(const IngestSession&) = delete;

  struct Output {
    std::vector<std::uint8_t> reply;  // frames to send back, in order
    bool close = false;               // after sending `reply`
    std::string reason;               // why the connection ends (for the log)
    std::uint32_t points_acknowledged = 0;
    // The rig proved its secret: the frames after the proof wait in the decoder
    // until the next feed (an empty one will do).
    bool authenticated = false;
    std::optional<acquisition::ErrorCode> error;  // the error frame sent, if any
  };
  Output feed(std::span<const std::uint8_t> bytes);

  [[nodiscard]] const std::string& rig_id() const { return rig_id_; }
  [[nodiscard]] const std::string& peer() const { return options_.peer; }
  [[nodiscard]] std::uint64_t samples_received() const { return samples_; }
  [[nodiscard]] bool authenticated() const { return stage_ == Stage::streaming; }
  // In the middle of something that must go on arriving: a partial frame, an open
  // point, or the handshake. What the minimum data rate applies to.
  [[nodiscard]] bool busy() const { return stage_ != Stage::streaming || current_ || decoder_.buffered() > 0; }
  [[nodiscard]] std::size_t open_point_bytes() const { return current_ ? current_->bytes : 0; }

 private:
  void handle(acquisition::Frame&& f, Output& out);
  void on_hello(const acquisition::Frame& f, Output& out);
  void on_auth(const acquisition::Frame& f, Output& out);
  void check_secret_unchanged() const;
  void hold(std::size_t bytes, std::uint64_t run, std::uint32_t point);
  void drop_current();
  void on_begin(const acquisition::PointBegin& b, Output& out);
  void on_block(acquisition::SampleBlock&& b);
  void on_tunnel(const acquisition::Tunnel& t);
  void on_end(const acquisition::PointEnd& e, Output& out);
  void fail(acquisition::ErrorCode code, const std::string& message, Output& out);
  void check_current(std::uint64_t run, std::uint32_t point, const char* frame) const;

  PointSink& sink_;
  IngestSessionOptions options_;
  acquisition::Decoder decoder_;
  std::string rig_id_;
  enum class Stage { hello, auth, streaming } stage_ = Stage::hello;
  acquisition::Digest nonce_{};
  acquisition::Digest verified_key_{};  // the stored key the rig's proof matched
  bool failed_ = false;
  struct Current {
    CompletedPoint point;
    bool already_stored = false;
    std::uint64_t test_point_id = 0;
    std::uint32_t next_block = 0;
    std::uint64_t samples = 0;
    std::size_t bytes = 0;  // held against the caps
  };
  std::optional<Current> current_;
  std::uint64_t samples_ = 0;
};

}  // namespace rotary::runs

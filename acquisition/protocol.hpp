#pragma once
// The rig ↔ rotaryd stream protocol, version 1 (see acquisition/PROTOCOL.md):
// length-prefixed little-endian frames, each closed by a CRC-32C.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rotary::acquisition {

inline constexpr std::uint32_t frame_magic = 0x59525452;  // "RTRY" on the wire
inline constexpr std::uint8_t protocol_version = 1;
inline constexpr std::size_t frame_header_bytes = 12;
inline constexpr std::size_t frame_trailer_bytes = 4;
inline constexpr std::uint32_t max_payload_bytes = 4u << 20;  // anything longer is refused
inline constexpr std::size_t sample_floats = 8;               // t offset, encoder, six bridges

enum class FrameType : std::uint8_t {
  hello = 1,
  point_begin = 2,
  sample_block = 3,
  tunnel = 4,
  point_end = 5,
  ack = 6,
  error = 7,
  welcome = 8,
  auth = 9,
};

enum class PointKind : std::uint8_t {
  zero = 0,     // wind off, model at rest: the bridges' zero readings for the run
  wind_on = 1,  // a measured test point
  tare = 2,     // wind off, rotating: weight and inertial loads
};

struct Hello {  // rig → daemon, first frame of a connection
  std::string rig_id;
  std::string software;
};

inline constexpr std::size_t nonce_bytes = 32;

struct Welcome {  // daemon → rig, answer to hello
  std::string server;
  std::array<std::uint8_t, nonce_bytes> nonce{};  // fresh per connection: what the rig's proof signs
};

struct Auth {  // rig → daemon, after the welcome: the proof of the rig's secret (rig_auth.hpp)
  std::array<std::uint8_t, nonce_bytes> proof{};
};

struct PointBegin {
  std::uint64_t run_id = 0;
  std::uint32_t point = 0;  // sequence number within the run, from 0
  PointKind kind = PointKind::wind_on;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double omega_b_2v = 0.0;
  double omega_rad_s = 0.0;  // arm rate of the measured window
  double de_deg = 0.0;
  double da_deg = 0.0;
  double dr_deg = 0.0;
  double sample_rate_hz = 0.0;
  std::uint32_t revolutions = 0;  // asked for; a static point has 0
  // When the point's window opened, seconds since the run's start on the rig's
  // clock: what the zeros' drift is interpolated in. Optional on the wire (a rig
  // that does not send it leaves it NaN: its zero is then the opening one only).
  double window_t_run_s = std::numeric_limits<double>::quiet_NaN();
};

struct SampleBlock {
  std::uint64_t run_id = 0;
  std::uint32_t point = 0;
  std::uint32_t block = 0;  // sequence number within the point, from 0
  double t0_s = 0.0;        // block start, seconds since the point's window opened
  // count × {t − t0 [s], encoder angle [rad], bridge 1…6 [mV/V]} as float32.
  std::vector<float> samples;
  [[nodiscard]] std::size_t count() const { return samples.size() / sample_floats; }
};

struct Tunnel {
  std::uint64_t run_id = 0;
  std::uint32_t point = 0;
  double t_s = 0.0;
  double q_pa = 0.0;
  double velocity_m_s = 0.0;
  double density_kg_m3 = 0.0;
  double temperature_k = 0.0;
};

struct PointEnd {
  std::uint64_t run_id = 0;
  std::uint32_t point = 0;
  std::uint32_t blocks = 0;  // how many sample blocks the point has
  std::uint64_t samples = 0;
  std::uint32_t tunnel_records = 0;
};

enum class AckStatus : std::uint8_t { stored = 0, already_stored = 1, rejected = 2 };

struct Ack {  // daemon → rig, once the reduced point is durable
  std::uint64_t run_id = 0;
  std::uint32_t point = 0;
  AckStatus status = AckStatus::stored;
  std::uint64_t test_point_id = 0;  // 0 for zero and tare points and rejections
  std::string message;
};

enum class ErrorCode : std::uint16_t {
  bad_magic = 1,
  bad_version = 2,
  bad_crc = 3,
  unknown_frame = 4,
  too_long = 5,
  malformed = 6,
  unknown_run = 7,
  unknown_point = 8,
  out_of_order = 9,
  internal = 10,
  unauthenticated = 11,  // no proof, a wrong one, or a rig with no secret
  point_too_large = 12,  // an open point over the connection's or the daemon's memory cap
  too_slow = 13,         // a hello deadline missed, or a stream below the minimum data rate
  busy = 14,             // every slot for authenticated rigs is taken
};

struct Error {  // daemon → rig, then the daemon closes the connection
  ErrorCode code = ErrorCode::internal;
  std::string message;
};

using Frame = std::variant<Hello, PointBegin, SampleBlock, Tunnel, PointEnd, Ack, Error, Welcome, Auth>;

FrameType frame_type(const Frame& f);
std::string_view frame_type_name(FrameType t);  // "unknown" for a type no frame has

// Appends the frame's bytes to `out`.
void encode(const Frame& f, std::vector<std::uint8_t>& out);
std::vector<std::uint8_t> encode(const Frame& f);

// A stream that is not the protocol. The connection it came on must be closed.
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(ErrorCode code, const std::string& message);
  [[nodiscard]] ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

// Incremental decoder: feed bytes as they arrive, take frames as they complete.
class Decoder {
 public:
  void feed(std::span<const std::uint8_t> bytes);
  // The next complete frame, nullopt if more bytes are needed. Throws ProtocolError;
  // after that the decoder is unusable.
  std::optional<Frame> next();
  [[nodiscard]] std::size_t buffered() const { return buffer_.size() - start_; }

 private:
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;
};

std::uint32_t crc32c(std::span<const std::uint8_t> bytes);           // the CPU's crc32 instruction where it has one
std::uint32_t crc32c_portable(std::span<const std::uint8_t> bytes);  // Boost.CRC's table

}  // namespace rotary::acquisition

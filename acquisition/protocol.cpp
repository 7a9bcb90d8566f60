#include "acquisition/protocol.hpp"

#include <boost/crc.hpp>

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "analysis/text/enum_names.hpp"

namespace rotary::acquisition {

static_assert(std::endian::native == std::endian::little,
              "the protocol is little-endian and this code copies numbers as they are in memory");

namespace {

using CrcCastagnoli = boost::crc_optimal<32, 0x1EDC6F41, 0xFFFFFFFF, 0xFFFFFFFF, true, true>;

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  template <class T>
  void put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  void put_enum(auto e) { put(static_cast<std::underlying_type_t<decltype(e)>>(e)); }
  void put_string(const std::string& s) {
    if (s.size() > 0xFFFF) throw std::invalid_argument("protocol strings are at most 65535 bytes");
    put(static_cast<std::uint16_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void put_bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  Reader(std::span<const std::uint8_t> in, FrameType type) : in_(in), type_(type) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double get_finite() {
    const double v = get<double>();
    if (!std::isfinite(v)) fail("a non-finite number");
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint16_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(in_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::span<const std::uint8_t> rest() { return in_.subspan(pos_); }
  template <std::size_t N>
  void get_bytes(std::array<std::uint8_t, N>& out) {
    need(N);
    std::memcpy(out.data(), in_.data() + pos_, N);
    pos_ += N;
  }
  // Reserved bytes are 0 (PROTOCOL.md): a frame that says otherwise is not one this
  // version wrote, and would not encode back to its own bytes.
  void reserved(std::size_t n) {
    need(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (in_[pos_ + i] != 0) fail("reserved bytes are not 0");
    }
    pos_ += n;
  }
  void done() const {
    if (pos_ != in_.size()) fail(std::to_string(in_.size() - pos_) + " bytes too many");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw ProtocolError(ErrorCode::malformed, std::string(frame_type_name(type_)) + " frame: " + what);
  }

 private:
  void need(std::size_t n) const {
    if (in_.size() - pos_ < n) fail("payload ends early");
  }
  std::span<const std::uint8_t> in_;
  FrameType type_;
  std::size_t pos_ = 0;
};

void encode_payload(const Frame& f, Writer& w) {
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, Hello>) {
          w.put_string(v.rig_id);
          w.put_string(v.software);
        } else if constexpr (std::is_same_v<T, Welcome>) {
          w.put_string(v.server);
          w.put(v.nonce);
        } else if constexpr (std::is_same_v<T, Auth>) {
          w.put(v.proof);
        } else if constexpr (std::is_same_v<T, PointBegin>) {
          w.put(v.run_id);
          w.put(v.point);
          w.put_enum(v.kind);
          w.put(std::array<std::uint8_t, 3>{});
          for (double d :
               {v.alpha_deg, v.beta_deg, v.omega_b_2v, v.omega_rad_s, v.de_deg, v.da_deg, v.dr_deg, v.sample_rate_hz}) {
            w.put(d);
          }
          w.put(v.revolutions);
          if (std::isfinite(v.window_t_run_s)) w.put(v.window_t_run_s);
        } else if constexpr (std::is_same_v<T, SampleBlock>) {
          if (v.samples.size() % sample_floats != 0) throw std::invalid_argument("a sample has 8 floats");
          w.put(v.run_id);
          w.put(v.point);
          w.put(v.block);
          w.put(v.t0_s);
          w.put(static_cast<std::uint32_t>(v.count()));
          w.put_bytes(v.samples.data(), v.samples.size() * sizeof(float));
        } else if constexpr (std::is_same_v<T, Tunnel>) {
          w.put(v.run_id);
          w.put(v.point);
          for (double d : {v.t_s, v.q_pa, v.velocity_m_s, v.density_kg_m3, v.temperature_k}) w.put(d);
        } else if constexpr (std::is_same_v<T, PointEnd>) {
          w.put(v.run_id);
          w.put(v.point);
          w.put(v.blocks);
          w.put(v.samples);
          w.put(v.tunnel_records);
        } else if constexpr (std::is_same_v<T, Ack>) {
          w.put(v.run_id);
          w.put(v.point);
          w.put_enum(v.status);
          w.put(std::array<std::uint8_t, 3>{});
          w.put(v.test_point_id);
          w.put_string(v.message);
        } else if constexpr (std::is_same_v<T, Error>) {
          w.put_enum(v.code);
          w.put_string(v.message);
        }
      },
      f);
}

PointKind point_kind(std::uint8_t k, const Reader& r) {
  if (k > 2) r.fail("unknown point kind " + std::to_string(k));
  return static_cast<PointKind>(k);
}

// One reader per frame type: each reads its fields in wire order and checks what
// the wire cannot (a rig id, a positive sample rate, a known kind).
Hello read_hello(Reader& r) {
  Hello h;
  h.rig_id = r.get_string();
  h.software = r.get_string();
  if (h.rig_id.empty()) r.fail("empty rig id");
  return h;
}

Welcome read_welcome(Reader& r) {
  Welcome w;
  w.server = r.get_string();
  r.get_bytes(w.nonce);
  return w;
}

Auth read_auth(Reader& r) {
  Auth a;
  r.get_bytes(a.proof);
  return a;
}

PointBegin read_point_begin(Reader& r) {
  PointBegin p;
  p.run_id = r.get<std::uint64_t>();
  p.point = r.get<std::uint32_t>();
  p.kind = point_kind(r.get<std::uint8_t>(), r);
  r.reserved(3);
  for (double* v :
       {&p.alpha_deg, &p.beta_deg, &p.omega_b_2v, &p.omega_rad_s, &p.de_deg, &p.da_deg, &p.dr_deg, &p.sample_rate_hz}) {
    *v = r.get_finite();
  }
  p.revolutions = r.get<std::uint32_t>();
  if (r.rest().size() == sizeof(double)) p.window_t_run_s = r.get_finite();  // optional, trailing
  if (p.sample_rate_hz <= 0.0) r.fail("non-positive sample rate");
  return p;
}

// The samples are the rest of the payload: their count must say so exactly.
SampleBlock read_sample_block(Reader& r) {
  SampleBlock b;
  b.run_id = r.get<std::uint64_t>();
  b.point = r.get<std::uint32_t>();
  b.block = r.get<std::uint32_t>();
  b.t0_s = r.get_finite();
  const auto count = r.get<std::uint32_t>();
  const auto rest = r.rest();
  if (rest.size() != std::size_t{count} * sample_floats * sizeof(float)) {
    r.fail("declares " + std::to_string(count) + " samples but carries " + std::to_string(rest.size()) + " bytes");
  }
  b.samples.resize(std::size_t{count} * sample_floats);
  std::memcpy(b.samples.data(), rest.data(), rest.size());
  return b;
}

Tunnel read_tunnel(Reader& r) {
  Tunnel t;
  t.run_id = r.get<std::uint64_t>();
  t.point = r.get<std::uint32_t>();
  for (double* v : {&t.t_s, &t.q_pa, &t.velocity_m_s, &t.density_kg_m3, &t.temperature_k}) *v = r.get_finite();
  return t;
}

PointEnd read_point_end(Reader& r) {
  PointEnd e;
  e.run_id = r.get<std::uint64_t>();
  e.point = r.get<std::uint32_t>();
  e.blocks = r.get<std::uint32_t>();
  e.samples = r.get<std::uint64_t>();
  e.tunnel_records = r.get<std::uint32_t>();
  return e;
}

Ack read_ack(Reader& r) {
  Ack a;
  a.run_id = r.get<std::uint64_t>();
  a.point = r.get<std::uint32_t>();
  const auto status = r.get<std::uint8_t>();
  if (status > 2) r.fail("unknown ack status");
  a.status = static_cast<AckStatus>(status);
  r.reserved(3);
  a.test_point_id = r.get<std::uint64_t>();
  a.message = r.get_string();
  return a;
}

Error read_error(Reader& r) {
  Error e;
  e.code = static_cast<ErrorCode>(r.get<std::uint16_t>());
  e.message = r.get_string();
  return e;
}

// A frame read whole: its reader must have used every byte of the payload.
template <class Read>
Frame whole(Reader& r, Read read) {
  Frame f = read(r);
  r.done();
  return f;
}

Frame decode_payload(FrameType type, std::span<const std::uint8_t> payload) {
  Reader r(payload, type);
  switch (type) {
    case FrameType::hello:
      return whole(r, read_hello);
    case FrameType::welcome:
      return whole(r, read_welcome);
    case FrameType::auth:
      return whole(r, read_auth);
    case FrameType::point_begin:
      return whole(r, read_point_begin);
    case FrameType::sample_block:
      return read_sample_block(r);  // it has read the whole payload
    case FrameType::tunnel:
      return whole(r, read_tunnel);
    case FrameType::point_end:
      return whole(r, read_point_end);
    case FrameType::ack:
      return whole(r, read_ack);
    case FrameType::error:
      return whole(r, read_error);
  }
  throw ProtocolError(ErrorCode::unknown_frame, "unknown frame type");
}

}  // namespace

std::uint32_t crc32c_portable(std::span<const std::uint8_t> bytes) {
  CrcCastagnoli crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
namespace {
// CRC-32C is the polynomial of the SSE 4.2 crc32 instruction: eight bytes a cycle or
// so, against one byte a few cycles for the table. Boost.CRC (above) is the fallback
// and the reference the tests compare with.
__attribute__((target("sse4.2"))) std::uint32_t crc32c_sse42(std::span<const std::uint8_t> bytes) {
  std::uint64_t crc = 0xFFFFFFFFu;
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  for (; n >= 8; n -= 8, p += 8) {
    std::uint64_t word;
    std::memcpy(&word, p, 8);
    crc = __builtin_ia32_crc32di(crc, word);
  }
  auto c = static_cast<std::uint32_t>(crc);
  for (; n > 0; --n, ++p) c = __builtin_ia32_crc32qi(c, *p);
  return c ^ 0xFFFFFFFFu;
}
const bool have_sse42 = __builtin_cpu_supports("sse4.2");
}  // namespace

std::uint32_t crc32c(std::span<const std::uint8_t> bytes) {
  return have_sse42 ? crc32c_sse42(bytes) : crc32c_portable(bytes);
}
#else
std::uint32_t crc32c(std::span<const std::uint8_t> bytes) { return crc32c_portable(bytes); }
#endif

FrameType frame_type(const Frame& f) {
  static constexpr FrameType types[] = {FrameType::hello,  FrameType::point_begin, FrameType::sample_block,
                                        FrameType::tunnel, FrameType::point_end,   FrameType::ack,
                                        FrameType::error,  FrameType::welcome,     FrameType::auth};
  return types[f.index()];
}

std::string_view frame_type_name(FrameType t) {
  constexpr analysis::EnumNames<FrameType, 9> names{{{{FrameType::hello, "hello"},
                                                      {FrameType::point_begin, "point begin"},
                                                      {FrameType::sample_block, "sample block"},
                                                      {FrameType::tunnel, "tunnel"},
                                                      {FrameType::point_end, "point end"},
                                                      {FrameType::ack, "ack"},
                                                      {FrameType::error, "error"},
                                                      {FrameType::welcome, "welcome"},
                                                      {FrameType::auth, "auth"}}}};
  const auto name = names.name(t);
  return name == "?" ? "unknown" : name;
}

ProtocolError::ProtocolError(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}

void encode(const Frame& f, std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  Writer w(out);
  w.put(frame_magic);
  w.put(protocol_version);
  w.put(static_cast<std::uint8_t>(frame_type(f)));
  w.put(std::uint16_t{0});
  w.put(std::uint32_t{0});  // payload length, filled in below
  encode_payload(f, w);
  const std::size_t payload = out.size() - start - frame_header_bytes;
  if (payload > max_payload_bytes) throw std::invalid_argument("frame payload over the protocol's limit");
  const auto length = static_cast<std::uint32_t>(payload);
  std::memcpy(out.data() + start + 8, &length, sizeof length);
  w.put(crc32c(std::span<const std::uint8_t>(out.data() + start, out.size() - start)));
}

std::vector<std::uint8_t> encode(const Frame& f) {
  std::vector<std::uint8_t> out;
  encode(f, out);
  return out;
}

void Decoder::feed(std::span<const std::uint8_t> bytes) {
  // Drop what has been consumed before growing, so the buffer stays one frame big.
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  } else if (start_ > (std::size_t{1} << 16) && start_ > buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Frame> Decoder::next() {
  const std::size_t available = buffer_.size() - start_;
  if (available < frame_header_bytes) return std::nullopt;
  const std::uint8_t* h = buffer_.data() + start_;
  std::uint32_t magic = 0;
  std::memcpy(&magic, h, 4);
  if (magic != frame_magic) throw ProtocolError(ErrorCode::bad_magic, "bad frame magic");
  if (h[4] != protocol_version) {
    throw ProtocolError(ErrorCode::bad_version, "protocol version " + std::to_string(h[4]) + " (this daemon speaks 1)");
  }
  const auto type = static_cast<FrameType>(h[5]);
  if (h[5] < 1 || h[5] > 9) throw ProtocolError(ErrorCode::unknown_frame, "unknown frame type " + std::to_string(h[5]));
  if (h[6] != 0 || h[7] != 0) throw ProtocolError(ErrorCode::malformed, "reserved header bytes are not 0");
  std::uint32_t length = 0;
  std::memcpy(&length, h + 8, 4);
  if (length > max_payload_bytes) {
    throw ProtocolError(ErrorCode::too_long, "frame payload of " + std::to_string(length) + " bytes (limit " +
                                                 std::to_string(max_payload_bytes) + ")");
  }
  const std::size_t total = frame_header_bytes + length + frame_trailer_bytes;
  if (available < total) return std::nullopt;
  std::uint32_t crc = 0;
  std::memcpy(&crc, h + frame_header_bytes + length, 4);
  if (crc != crc32c(std::span<const std::uint8_t>(h, frame_header_bytes + length))) {
    throw ProtocolError(ErrorCode::bad_crc, "CRC mismatch in a " + std::string(frame_type_name(type)) + " frame");
  }
  Frame f = decode_payload(type, std::span<const std::uint8_t>(h + frame_header_bytes, length));
  start_ += total;
  return f;
}

}  // namespace rotary::acquisition

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "acquisition/protocol.hpp"

using namespace rotary::acquisition;

namespace {

std::vector<Frame> every_frame_type() {
  SampleBlock block{7, 3, 2, 0.25, {}};
  for (int i = 0; i < 5 * 8; ++i) block.samples.push_back(static_cast<float>(i) * 0.5f - 3.0f);
  return {
      Hello{"sim-1", "rotary-rig-sim 0.1.0"},
      Welcome{"rotaryd 0.1.0", {1, 2, 3, 250, 251, 252}},
      Auth{{9, 8, 7, 0, 0, 255}},
      PointBegin{7, 3, PointKind::tare, 35.0, -5.0, 0.15, 3.59, -20.0, 0.0, -30.0, 1000.0, 10},
      block,
      Tunnel{7, 3, 1.5, 380.2, 24.9, 1.225, 288.15},
      PointEnd{7, 3, 9, 4321, 77},
      Ack{7, 3, AckStatus::already_stored, 12345, "duplicate"},
      Error{ErrorCode::bad_crc, "CRC mismatch"},
  };
}

std::vector<Frame> decode_all(const std::vector<std::uint8_t>& bytes, std::size_t chunk) {
  Decoder d;
  std::vector<Frame> out;
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    d.feed(std::span<const std::uint8_t>(bytes).subspan(i, std::min(chunk, bytes.size() - i)));
    while (auto f = d.next()) out.push_back(std::move(*f));
  }
  EXPECT_EQ(d.buffered(), 0u);
  return out;
}

ErrorCode error_of(const std::vector<std::uint8_t>& bytes) {
  Decoder d;
  d.feed(bytes);
  try {
    while (d.next()) {
    }
  } catch (const ProtocolError& e) {
    return e.code();
  }
  ADD_FAILURE() << "no protocol error";
  return ErrorCode::internal;
}

void set_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

// Re-seal a frame whose header or payload a test changed, so that only that change is wrong.
void reseal(std::vector<std::uint8_t>& b) {
  std::uint32_t len = 0;
  std::memcpy(&len, b.data() + 8, 4);
  const std::uint32_t crc = crc32c(std::span<const std::uint8_t>(b.data(), frame_header_bytes + len));
  std::memcpy(b.data() + frame_header_bytes + len, &crc, 4);
}

}  // namespace

TEST(Protocol, Crc32cMatchesTheStandardCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(crc32c(std::span(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())), 0xE3069283u);
}

// The hardware CRC and Boost's table agree on every length and alignment.
TEST(Protocol, Crc32cOfTheCpuEqualsTheTableImplementation) {
  std::vector<std::uint8_t> data(4099);
  std::uint32_t x = 12345;
  for (auto& b : data) b = static_cast<std::uint8_t>((x = x * 1103515245u + 12345u) >> 24);
  for (std::size_t offset : {0u, 1u, 3u, 7u}) {
    for (std::size_t len : {0u, 1u, 7u, 8u, 9u, 63u, 64u, 1000u, 4092u}) {
      const std::span<const std::uint8_t> s(data.data() + offset, len);
      EXPECT_EQ(crc32c(s), crc32c_portable(s)) << offset << " " << len;
    }
  }
}

TEST(Protocol, EveryFrameTypeRoundTripsWhateverTheChunking) {
  const auto frames = every_frame_type();
  std::vector<std::uint8_t> bytes;
  for (const auto& f : frames) encode(f, bytes);
  for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{64}, bytes.size()}) {
    const auto back = decode_all(bytes, chunk);
    ASSERT_EQ(back.size(), frames.size()) << "chunk " << chunk;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(back[i].index(), frames[i].index());
      EXPECT_EQ(encode(back[i]), encode(frames[i])) << frame_type_name(frame_type(frames[i]));
    }
  }
  const auto blocks = decode_all(encode(frames[4]), 3);
  const auto& b = std::get<SampleBlock>(blocks.at(0));
  EXPECT_EQ(b.count(), 5u);
  EXPECT_EQ(b.samples[9], 1.5f);
  const auto begins = decode_all(encode(frames[3]), 5);
  const auto& p = std::get<PointBegin>(begins.at(0));
  EXPECT_EQ(p.kind, PointKind::tare);
  EXPECT_EQ(p.dr_deg, -30.0);
}

TEST(Protocol, BadMagicVersionTypeCrcAndLengthAreRefused) {
  const auto good = encode(Tunnel{1, 2, 0.0, 100.0, 12.8, 1.225, 288.15});
  auto b = good;
  b[0] ^= 0xFF;
  EXPECT_EQ(error_of(b), ErrorCode::bad_magic);
  b = good;
  b[4] = 9;
  EXPECT_EQ(error_of(b), ErrorCode::bad_version);
  b = good;
  b[5] = 42;
  EXPECT_EQ(error_of(b), ErrorCode::unknown_frame);
  b = good;
  b[20] ^= 0x01;  // a payload bit flipped in transit
  EXPECT_EQ(error_of(b), ErrorCode::bad_crc);
  b = good;
  set_u32(b, 8, 0xFFFFFFF0u);  // absurd length: refused before any allocation
  EXPECT_EQ(error_of(b), ErrorCode::too_long);
}

TEST(Protocol, MalformedPayloadsAreRefused) {
  auto b = encode(SampleBlock{1, 0, 0, 0.0, std::vector<float>(16, 0.0f)});
  set_u32(b, frame_header_bytes + 24, 3);  // claims 3 samples, carries 2
  reseal(b);
  EXPECT_EQ(error_of(b), ErrorCode::malformed);
  auto p = encode(PointBegin{1, 0, PointKind::wind_on, 10, 0, 0.1, 1, 0, 0, 0, 1000, 5});
  p[frame_header_bytes + 12] = 7;  // unknown point kind
  reseal(p);
  EXPECT_EQ(error_of(p), ErrorCode::malformed);
  auto nan = encode(PointBegin{1, 0, PointKind::wind_on, std::nan(""), 0, 0.1, 1, 0, 0, 0, 1000, 5});
  EXPECT_EQ(error_of(nan), ErrorCode::malformed);
  auto hello = encode(Hello{"", "x"});
  EXPECT_EQ(error_of(hello), ErrorCode::malformed);
  // A proof or a nonce is exactly 32 bytes: one short (the length and the CRC made
  // to agree) is malformed, not a shorter proof.
  for (auto frame : {encode(Auth{}), encode(Welcome{"rotaryd", {}})}) {
    std::uint32_t len = 0;
    std::memcpy(&len, frame.data() + 8, 4);
    frame.erase(frame.begin() + static_cast<std::ptrdiff_t>(frame_header_bytes + len - 1),
                frame.begin() + static_cast<std::ptrdiff_t>(frame_header_bytes + len));
    set_u32(frame, 8, len - 1);
    reseal(frame);
    EXPECT_EQ(error_of(frame), ErrorCode::malformed);
  }
}

TEST(Protocol, TruncatedFramesWaitForMoreBytes) {
  const auto b = encode(PointEnd{1, 2, 3, 4, 5});
  Decoder d;
  d.feed(std::span<const std::uint8_t>(b).first(b.size() - 1));
  EXPECT_FALSE(d.next().has_value());
  EXPECT_EQ(d.buffered(), b.size() - 1);
  d.feed(std::span<const std::uint8_t>(b).last(1));
  EXPECT_TRUE(d.next().has_value());
}

TEST(Protocol, APointBeginsWindowTimeIsOptionalOnTheWire) {
  PointBegin timed{7, 3, PointKind::wind_on, 35.0, -5.0, 0.15, 3.59, -20.0, 0.0, -30.0, 1000.0, 10};
  timed.window_t_run_s = 1234.5;
  PointBegin untimed = timed;
  untimed.window_t_run_s = std::nan("");
  const auto with = encode(timed);
  const auto without = encode(untimed);
  EXPECT_EQ(with.size(), without.size() + sizeof(double));  // a rig that does not know leaves it out
  const auto back = decode_all(with, with.size());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(std::get<PointBegin>(back[0]).window_t_run_s, 1234.5);
  const auto old = decode_all(without, without.size());
  ASSERT_EQ(old.size(), 1u);
  EXPECT_TRUE(std::isnan(std::get<PointBegin>(old[0]).window_t_run_s));
  // Anything else after the revolutions is still a malformed payload.
  auto odd = without;
  std::uint32_t len = 0;
  std::memcpy(&len, odd.data() + 8, 4);
  odd.insert(odd.begin() + static_cast<std::ptrdiff_t>(frame_header_bytes + len), 4, std::uint8_t{0});
  set_u32(odd, 8, len + 4);
  reseal(odd);
  EXPECT_EQ(error_of(odd), ErrorCode::malformed);
}

// Found by the fuzzer: a frame with non-zero reserved bytes was taken, and encoded
// back to other bytes (zeros there). Reserved bytes are 0, in the header and in the
// point-begin and ack payloads.
TEST(Protocol, ReservedBytesThatAreNotZeroAreRefused) {
  auto header = encode(Welcome{"rotaryd"});
  header[7] = 0xf4;
  reseal(header);
  EXPECT_EQ(error_of(header), ErrorCode::malformed);
  auto begin = encode(PointBegin{1, 0, PointKind::wind_on, 10, 0, 0.1, 1, 0, 0, 0, 1000, 5});
  begin[frame_header_bytes + 8 + 4 + 1] = 1;  // after run, point and kind
  reseal(begin);
  EXPECT_EQ(error_of(begin), ErrorCode::malformed);
  auto ack = encode(Ack{7, 3, AckStatus::stored, 1, ""});
  ack[frame_header_bytes + 8 + 4 + 1 + 2] = 9;
  reseal(ack);
  EXPECT_EQ(error_of(ack), ErrorCode::malformed);
}

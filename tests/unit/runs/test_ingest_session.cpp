// The ingest side of the protocol with no socket: frame order, idempotent resends,
// every bad-stream case, and what reaches the sink. These sessions are the
// in-process rig's, which proves no secret (the proof: test_ingest_session_auth.cpp).
#include <gtest/gtest.h>

#include <cstring>

#include "server/runs/ingest_session.hpp"

using namespace rotary;
using namespace rotary::acquisition;
using rotary::runs::CompletedPoint;
using rotary::runs::IngestSession;
using rotary::runs::PointSink;

namespace {

// A run 7 of three points for rig "r1"; point 0 is already stored.
class FakeSink : public PointSink {
 public:
  Admission admit(const std::string& rig, const PointBegin& b) override {
    ++admitted;
    if (b.run_id != 7 || rig != "r1") return {Admission::Kind::refuse, ErrorCode::unknown_run, "no such run here"};
    if (b.point == 0) return {Admission::Kind::already_stored, {}, {}, 0};
    if (b.point > 2) return {Admission::Kind::refuse, ErrorCode::unknown_point, "run 7 has three points"};
    return {Admission::Kind::accept, {}, {}, 0};
  }
  Ack complete(const std::string&, CompletedPoint&& p) override {
    if (fail_store) throw std::runtime_error("disk full");
    completed.push_back(std::move(p));
    return {7, completed.back().begin.point, AckStatus::stored, 100 + completed.size(), ""};
  }
  int admitted = 0;
  bool fail_store = false;
  std::vector<CompletedPoint> completed;
};

std::vector<std::uint8_t> bytes(std::initializer_list<Frame> frames) {
  std::vector<std::uint8_t> out;
  for (const auto& f : frames) encode(f, out);
  return out;
}

PointBegin begin(std::uint32_t point) {
  PointBegin b;
  b.run_id = 7;
  b.point = point;
  b.alpha_deg = 20;
  b.omega_b_2v = 0.1;
  b.omega_rad_s = 5;
  b.sample_rate_hz = 1000;
  b.revolutions = 3;
  return b;
}

SampleBlock block(std::uint32_t point, std::uint32_t seq, std::size_t samples = 4) {
  SampleBlock b;
  b.run_id = 7;
  b.point = point;
  b.block = seq;
  b.t0_s = seq * 0.004;
  for (std::size_t i = 0; i < samples * sample_floats; ++i) b.samples.push_back(static_cast<float>(i));
  return b;
}

std::vector<Frame> replies(const IngestSession::Output& out) {
  Decoder d;
  d.feed(out.reply);
  std::vector<Frame> frames;
  while (auto f = d.next()) frames.push_back(*f);
  return frames;
}

ErrorCode error_code(const IngestSession::Output& out) {
  const auto frames = replies(out);
  EXPECT_FALSE(frames.empty());
  EXPECT_TRUE(out.close);
  if (frames.empty()) return ErrorCode::internal;
  const auto* e = std::get_if<Error>(&frames.back());
  EXPECT_NE(e, nullptr) << "the last reply must be an error frame";
  return e ? e->code : ErrorCode::internal;
}

const Frame hello = Hello{"r1", "test"};

rotary::runs::IngestSessionOptions in_process() { return {.peer = "test", .server_name = "rotaryd test"}; }

}  // namespace

TEST(IngestSession, AWholePointReachesTheSinkAndIsAcknowledged) {
  FakeSink sink;
  IngestSession s(sink, in_process());
  const auto out = s.feed(bytes(
      {hello, begin(1), block(1, 0), block(1, 1), Tunnel{7, 1, 0.1, 380, 25, 1.2, 288}, PointEnd{7, 1, 2, 8, 1}}));
  EXPECT_FALSE(out.close) << out.reason;
  const auto frames = replies(out);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<Welcome>(frames[0]));
  const auto& ack = std::get<Ack>(frames[1]);
  EXPECT_EQ(ack.status, AckStatus::stored);
  EXPECT_EQ(ack.point, 1u);
  EXPECT_EQ(ack.test_point_id, 101u);
  ASSERT_EQ(sink.completed.size(), 1u);
  EXPECT_EQ(sink.completed[0].blocks.size(), 2u);
  EXPECT_EQ(sink.completed[0].tunnel.size(), 1u);
  EXPECT_EQ(s.samples_received(), 8u);
}

TEST(IngestSession, ByteByByteIsTheSameAsAllAtOnce) {
  FakeSink sink;
  IngestSession s(sink, in_process());
  const auto all = bytes({hello, begin(1), block(1, 0), PointEnd{7, 1, 1, 4, 0}});
  std::size_t acks = 0;
  for (auto b : all) {
    const auto out = s.feed(std::span(&b, 1));
    ASSERT_FALSE(out.close) << out.reason;
    acks += out.points_acknowledged;
  }
  EXPECT_EQ(acks, 1u);
  ASSERT_EQ(sink.completed.size(), 1u);
  EXPECT_EQ(sink.completed[0].blocks[0].samples, block(1, 0).samples);
}

TEST(IngestSession, ResentBlocksAndStoredPointsAreIdempotent) {
  FakeSink sink;
  IngestSession s(sink, in_process());
  // Point 0 is stored already: its resend is acknowledged again, not stored twice.
  auto out = s.feed(bytes({hello, begin(0), block(0, 0), PointEnd{7, 0, 1, 4, 0}}));
  auto frames = replies(out);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(std::get<Ack>(frames[1]).status, AckStatus::already_stored);
  EXPECT_TRUE(sink.completed.empty());
  // A block sent twice is taken once; a point begun again starts over.
  out = s.feed(bytes(
      {begin(1), block(1, 0), block(1, 0), begin(1), block(1, 0), block(1, 1), block(1, 1), PointEnd{7, 1, 2, 8, 0}}));
  EXPECT_FALSE(out.close) << out.reason;
  ASSERT_EQ(sink.completed.size(), 1u);
  EXPECT_EQ(sink.completed[0].blocks.size(), 2u);
}

TEST(IngestSession, FramesBeforeHelloAndRigOnlyFramesAreRefused) {
  FakeSink sink;
  IngestSession a(sink, in_process());
  EXPECT_EQ(error_code(a.feed(bytes({begin(1)}))), ErrorCode::malformed);
  IngestSession b(sink, in_process());
  EXPECT_EQ(error_code(b.feed(bytes({hello, Ack{7, 1, AckStatus::stored, 0, ""}}))), ErrorCode::malformed);
  IngestSession c(sink, in_process());
  EXPECT_EQ(error_code(c.feed(bytes({hello, hello}))), ErrorCode::malformed);
  // Once failed, the session takes nothing more.
  const auto after = c.feed(bytes({begin(1)}));
  EXPECT_TRUE(after.close);
  EXPECT_EQ(sink.admitted, 0);
}

TEST(IngestSession, BadBytesCloseTheConnectionWithTheReason) {
  const auto good = bytes({hello});
  const auto corrupt = [&](std::size_t at, std::uint8_t x) {
    auto b = good;
    b[at] ^= x;
    return b;
  };
  struct Case {
    std::vector<std::uint8_t> bytes;
    ErrorCode code;
  };
  auto absurd = good;
  const std::uint32_t huge = 0x7FFFFFFF;
  std::memcpy(absurd.data() + 8, &huge, 4);
  for (const auto& c : {Case{corrupt(0, 0xFF), ErrorCode::bad_magic}, Case{corrupt(5, 0x40), ErrorCode::unknown_frame},
                        Case{corrupt(14, 0x01), ErrorCode::bad_crc}, Case{absurd, ErrorCode::too_long}}) {
    FakeSink sink;
    IngestSession s(sink, in_process());
    const auto out = s.feed(c.bytes);
    EXPECT_EQ(error_code(out), c.code) << out.reason;
    EXPECT_FALSE(out.reason.empty());
  }
}

TEST(IngestSession, ATruncatedPointIsNeverStored) {
  FakeSink sink;
  IngestSession s(sink, in_process());
  auto all = bytes({hello, begin(1), block(1, 0), PointEnd{7, 1, 1, 4, 0}});
  all.resize(all.size() - 3);  // the connection drops inside the point end
  const auto out = s.feed(all);
  EXPECT_FALSE(out.close);
  EXPECT_EQ(out.points_acknowledged, 0u);
  EXPECT_TRUE(sink.completed.empty());
}

TEST(IngestSession, UnknownRunsPointsAndOrderViolationsAreRefused) {
  FakeSink sink;
  {
    IngestSession s(sink, in_process());
    PointBegin other = begin(1);
    other.run_id = 8;
    EXPECT_EQ(error_code(s.feed(bytes({hello, other}))), ErrorCode::unknown_run);
  }
  {
    IngestSession s(sink, in_process());
    EXPECT_EQ(error_code(s.feed(bytes({Hello{"r2", "test"}, begin(1)}))), ErrorCode::unknown_run)
        << "another rig's run";
  }
  {
    IngestSession s(sink, in_process());
    EXPECT_EQ(error_code(s.feed(bytes({hello, begin(5)}))), ErrorCode::unknown_point);
  }
  {
    IngestSession s(sink, in_process());
    EXPECT_EQ(error_code(s.feed(bytes({hello, block(1, 0)}))), ErrorCode::unknown_point) << "samples before a begin";
  }
  {
    IngestSession s(sink, in_process());
    EXPECT_EQ(error_code(s.feed(bytes({hello, begin(1), block(2, 0)}))), ErrorCode::unknown_point)
        << "samples of another point";
  }
  {
    IngestSession s(sink, in_process());
    EXPECT_EQ(error_code(s.feed(bytes({hello, begin(1), block(1, 1)}))), ErrorCode::out_of_order);
  }
  {
    IngestSession s(sink, in_process());
    EXPECT_EQ(error_code(s.feed(bytes({hello, begin(1), block(1, 0), PointEnd{7, 1, 2, 8, 0}}))), ErrorCode::malformed)
        << "a point end that counts blocks that never came";
  }
  EXPECT_TRUE(sink.completed.empty());
}

TEST(IngestSession, AStoreFailureIsNotAcknowledged) {
  FakeSink sink;
  sink.fail_store = true;
  IngestSession s(sink, in_process());
  const auto out = s.feed(bytes({hello, begin(1), block(1, 0), PointEnd{7, 1, 1, 4, 0}}));
  EXPECT_EQ(error_code(out), ErrorCode::internal);
  for (const auto& f : replies(out)) EXPECT_FALSE(std::holds_alternative<Ack>(f));
  EXPECT_NE(out.reason.find("disk full"), std::string::npos);
}

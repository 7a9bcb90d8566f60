// A TCP rig's session: it proves a registered rig's secret before anything it sends
// is taken, and its open points are held within the connection's and the daemon's
// memory caps.
#include <gtest/gtest.h>

#include <map>

#include "acquisition/rig_auth.hpp"
#include "server/runs/ingest_session.hpp"

namespace ingest_auth {  // named: the unity build puts this beside test_ingest_session.cpp

using namespace rotary;
using namespace rotary::acquisition;
using rotary::runs::IngestSession;

class Keys : public runs::RigKeys {
 public:
  std::optional<Digest> stored_key(const std::string& rig) override {
    const auto it = keys.find(rig);
    if (it == keys.end()) return std::nullopt;
    return it->second;
  }
  std::map<std::string, Digest> keys;
};

// Accepts every point of run 3 and stores it.
class Sink : public runs::PointSink {
 public:
  Admission admit(const std::string&, const PointBegin& b) override {
    ++admitted;
    if (b.run_id != 3) return {Admission::Kind::refuse, ErrorCode::unknown_run, "no such run"};
    return {};
  }
  Ack complete(const std::string&, runs::CompletedPoint&& p) override {
    ++stored;
    return {3, p.begin.point, AckStatus::stored, 50 + p.begin.point, ""};
  }
  int admitted = 0;
  int stored = 0;
};

const std::string secret = generate_rig_secret();

std::vector<Frame> frames_of(const std::vector<std::uint8_t>& bytes) {
  Decoder d;
  d.feed(bytes);
  std::vector<Frame> out;
  while (auto f = d.next()) out.push_back(*f);
  return out;
}

std::optional<ErrorCode> refusal(const IngestSession::Output& out) {
  const auto frames = frames_of(out.reply);
  if (frames.empty() || !out.close) return std::nullopt;
  const auto* e = std::get_if<Error>(&frames.back());
  if (!e) return std::nullopt;
  return e->code;
}

PointBegin point_begin(std::uint32_t point) {
  PointBegin b;
  b.run_id = 3;
  b.point = point;
  b.sample_rate_hz = 1000;
  return b;
}

SampleBlock samples(std::uint32_t point, std::uint32_t seq, std::size_t count) {
  return {3, point, seq, 0.0, std::vector<float>(count * sample_floats, 0.5f)};
}

class IngestAuth : public ::testing::Test {
 protected:
  IngestAuth() { keys_.keys["tunnel-a"] = stored_key(secret); }
  IngestSession session(std::size_t max_point_bytes = std::size_t{64} << 20, runs::OpenPointBudget* budget = nullptr) {
    return IngestSession(sink_, {.peer = "test",
                                 .server_name = "rotaryd test",
                                 .keys = &keys_,
                                 .max_point_bytes = max_point_bytes,
                                 .budget = budget});
  }
  // Hello, and the nonce of the welcome.
  static Digest greet(IngestSession& s, const std::string& rig) {
    const auto out = s.feed(encode(Hello{rig, "test"}));
    EXPECT_FALSE(out.close) << out.reason;
    const auto frames = frames_of(out.reply);
    EXPECT_EQ(frames.size(), 1u);
    return std::get<Welcome>(frames.at(0)).nonce;
  }
  static IngestSession::Output prove(IngestSession& s, const std::string& rig, const std::string& with_secret) {
    const auto nonce = greet(s, rig);
    return s.feed(encode(Auth{rig_proof(with_secret, rig, nonce)}));
  }
  Keys keys_;
  Sink sink_;
};

TEST_F(IngestAuth, ARigThatProvesItsSecretStreams) {
  auto s = session();
  EXPECT_TRUE(s.busy()) << "the handshake must go on arriving";
  const auto out = prove(s, "tunnel-a", secret);
  EXPECT_TRUE(out.authenticated);
  EXPECT_FALSE(out.close) << out.reason;
  EXPECT_TRUE(s.authenticated());
  EXPECT_FALSE(s.busy());
  std::vector<std::uint8_t> point;
  for (const Frame& f : {Frame{point_begin(1)}, Frame{samples(1, 0, 4)}, Frame{PointEnd{3, 1, 1, 4, 0}}}) {
    encode(f, point);
  }
  const auto acked = s.feed(point);
  EXPECT_EQ(acked.points_acknowledged, 1u) << acked.reason;
  EXPECT_EQ(sink_.stored, 1);
}

TEST_F(IngestAuth, FramesAfterTheProofWaitUntilTheConnectionHasTakenASlot) {
  auto s = session();
  const auto nonce = greet(s, "tunnel-a");
  std::vector<std::uint8_t> bytes;
  encode(Auth{rig_proof(secret, "tunnel-a", nonce)}, bytes);
  for (const Frame& f : {Frame{point_begin(1)}, Frame{samples(1, 0, 4)}, Frame{PointEnd{3, 1, 1, 4, 0}}}) {
    encode(f, bytes);
  }
  const auto first = s.feed(bytes);
  EXPECT_TRUE(first.authenticated);
  EXPECT_EQ(sink_.admitted, 0) << "nothing after the proof is taken up in the same feed";
  const auto rest = s.feed({});
  EXPECT_FALSE(rest.authenticated);
  EXPECT_EQ(rest.points_acknowledged, 1u) << rest.reason;
}

TEST_F(IngestAuth, NoProofAWrongOneOrAnUnregisteredRigIsRefusedBeforeAnyPoint) {
  {
    auto s = session();
    greet(s, "tunnel-a");
    const auto out = s.feed(encode(point_begin(0)));
    EXPECT_EQ(refusal(out), ErrorCode::unauthenticated);
    EXPECT_NE(out.reason.find("before proving its secret"), std::string::npos) << out.reason;
  }
  {
    auto s = session();
    const auto out = prove(s, "tunnel-a", generate_rig_secret());
    EXPECT_EQ(refusal(out), ErrorCode::unauthenticated);
    EXPECT_FALSE(out.authenticated);
    EXPECT_NE(out.reason.find("does not match"), std::string::npos) << out.reason;
  }
  {
    auto s = session();
    const auto out = prove(s, "tunnel-b", secret);
    EXPECT_EQ(refusal(out), ErrorCode::unauthenticated);
    EXPECT_NE(out.reason.find("POST /api/v1/rigs"), std::string::npos) << "says how to register: " << out.reason;
  }
  {
    // A proof recorded on one connection is worthless on the next: the nonce differs.
    auto a = session();
    const auto nonce = greet(a, "tunnel-a");
    const auto recorded = encode(Auth{rig_proof(secret, "tunnel-a", nonce)});
    auto b = session();
    greet(b, "tunnel-a");
    EXPECT_EQ(refusal(b.feed(recorded)), ErrorCode::unauthenticated);
    EXPECT_TRUE(a.feed(recorded).authenticated);
  }
  EXPECT_EQ(sink_.admitted, 0);
}

TEST_F(IngestAuth, AnOpenPointOverTheConnectionsCapIsRefused) {
  auto s = session(4096);  // 128 samples of 32 bytes, less what a block costs besides
  ASSERT_TRUE(prove(s, "tunnel-a", secret).authenticated);
  auto out = s.feed(encode(point_begin(1)));
  std::uint32_t seq = 0;
  while (!out.close && seq < 100) out = s.feed(encode(samples(1, seq++, 16)));
  EXPECT_EQ(refusal(out), ErrorCode::point_too_large);
  EXPECT_LT(seq, 10u) << "refused within the cap, not after";
  EXPECT_NE(out.reason.find("connection's cap"), std::string::npos) << out.reason;
  EXPECT_EQ(sink_.stored, 0);
}

TEST_F(IngestAuth, OpenPointsShareTheDaemonsCapAndGiveItBack) {
  runs::OpenPointBudget budget(std::size_t{64} << 10);
  auto a = session(std::size_t{1} << 20, &budget);
  auto b = session(std::size_t{1} << 20, &budget);
  ASSERT_TRUE(prove(a, "tunnel-a", secret).authenticated);
  ASSERT_TRUE(prove(b, "tunnel-a", secret).authenticated);
  a.feed(encode(point_begin(1)));
  for (std::uint32_t i = 0; i < 6; ++i) ASSERT_FALSE(a.feed(encode(samples(1, i, 256))).close);  // 6 × 8 KiB
  EXPECT_GE(budget.used(), std::size_t{48} << 10);
  b.feed(encode(point_begin(2)));
  auto out = b.feed(encode(samples(2, 0, 256)));
  ASSERT_FALSE(out.close) << out.reason;
  out = b.feed(encode(samples(2, 1, 256)));
  EXPECT_EQ(refusal(out), ErrorCode::point_too_large) << "the second connection finds the cap full";
  EXPECT_NE(out.reason.find("daemon's"), std::string::npos) << out.reason;
  const auto acked = a.feed(encode(PointEnd{3, 1, 6, 6 * 256, 0}));
  EXPECT_EQ(acked.points_acknowledged, 1u) << acked.reason;
  {
    auto c = session(std::size_t{1} << 20, &budget);
    ASSERT_TRUE(prove(c, "tunnel-a", secret).authenticated);
    c.feed(encode(point_begin(4)));
    ASSERT_FALSE(c.feed(encode(samples(4, 0, 256))).close);
    EXPECT_GT(budget.used(), 0u);
  }  // a session that ends with a point open gives its memory back
  EXPECT_EQ(budget.used(), b.open_point_bytes());
}

}  // namespace ingest_auth

namespace ingest_auth {

TEST_F(IngestAuth, ANewSecretCutsOffAConnectionThatProvedTheOldOne) {
  auto s = session();
  ASSERT_TRUE(prove(s, "tunnel-a", secret).authenticated);
  std::vector<std::uint8_t> point;
  for (const Frame& f : {Frame{point_begin(1)}, Frame{samples(1, 0, 4)}, Frame{PointEnd{3, 1, 1, 4, 0}}}) {
    encode(f, point);
  }
  ASSERT_EQ(s.feed(point).points_acknowledged, 1u);
  keys_.keys["tunnel-a"] = stored_key(generate_rig_secret());  // an admin issued a new secret
  const auto out = s.feed(encode(point_begin(2)));
  EXPECT_EQ(refusal(out), ErrorCode::unauthenticated);
  EXPECT_NE(out.reason.find("secret was replaced"), std::string::npos) << out.reason;
  EXPECT_EQ(sink_.stored, 1);
}

}  // namespace ingest_auth

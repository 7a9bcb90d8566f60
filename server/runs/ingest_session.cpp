#include "server/runs/ingest_session.hpp"

namespace rotary::runs {
namespace {

using namespace acquisition;

// A frame that breaks the protocol's rules, though well formed.
struct Violation {
  ErrorCode code;
  std::string message;
};

std::string point_name(std::uint64_t run, std::uint32_t point) {
  return "run " + std::to_string(run) + " point " + std::to_string(point);
}

std::string mib(std::size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

}  // namespace

IngestSession::IngestSession(PointSink& sink, IngestSessionOptions options)
    : sink_(sink), options_(std::move(options)) {}

IngestSession::~IngestSession() { drop_current(); }

void IngestSession::drop_current() {
  if (current_ && options_.budget) options_.budget->release(current_->bytes);
  current_.reset();
}

// Counts `bytes` more of the open point against the connection's cap and the daemon's.
void IngestSession::hold(std::size_t bytes, std::uint64_t run, std::uint32_t point) {
  auto& c = *current_;
  if (c.bytes + bytes > options_.max_point_bytes) {
    throw Violation{ErrorCode::point_too_large,
                    point_name(run, point) + " holds more than " + mib(options_.max_point_bytes) +
                        " of samples and tunnel records (a connection's cap for an open point)"};
  }
  if (options_.budget && !options_.budget->reserve(bytes)) {
    throw Violation{ErrorCode::point_too_large, point_name(run, point) + " does not fit: the rigs' open points hold " +
                                                    mib(options_.budget->used()) + " of the daemon's " +
                                                    mib(options_.budget->cap()) +
                                                    "; send it again once other points have ended"};
  }
  c.bytes += bytes;
}

IngestSession::Output IngestSession::feed(std::span<const std::uint8_t> bytes) {
  Output out;
  if (failed_) {
    out.close = true;
    out.reason = "the connection already failed";
    return out;
  }
  try {
    decoder_.feed(bytes);
    while (!failed_) {
      auto frame = decoder_.next();
      if (!frame) break;
      handle(std::move(*frame), out);
      // The connection claims a rig's slot before anything after the proof is taken
      // up: it feeds nothing more to carry on from here.
      if (out.authenticated) break;
    }
  } catch (const ProtocolError& e) {
    fail(e.code(), e.what(), out);
  } catch (const Violation& v) {
    fail(v.code, v.message, out);
  } catch (const std::exception& e) {
    // The sink could not store the point: nothing of it was acknowledged.
    fail(ErrorCode::internal, std::string("the point could not be stored: ") + e.what(), out);
  }
  return out;
}

void IngestSession::fail(ErrorCode code, const std::string& message, Output& out) {
  failed_ = true;
  out.error = code;
  encode(Error{code, message}, out.reply);
  out.close = true;
  out.reason = message;
}

void IngestSession::on_hello(const Frame& f, Output& out) {
  const auto* hello = std::get_if<Hello>(&f);
  if (!hello) {
    throw Violation{ErrorCode::malformed,
                    "the first frame must be hello, not " + std::string(frame_type_name(frame_type(f)))};
  }
  if (hello->rig_id.empty() || hello->rig_id.size() > 64) {
    throw Violation{ErrorCode::malformed, "hello: the rig id must be 1 to 64 bytes"};
  }
  rig_id_ = hello->rig_id;
  nonce_ = random_nonce();
  encode(Welcome{options_.server_name, nonce_}, out.reply);
  stage_ = options_.keys ? Stage::auth : Stage::streaming;
}

// The proof is checked against the rig's stored key; a rig with no secret cannot
// stream at all (an admin registers it first).
void IngestSession::on_auth(const Frame& f, Output& out) {
  const auto* auth = std::get_if<Auth>(&f);
  if (!auth) {
    throw Violation{ErrorCode::unauthenticated, "rig '" + rig_id_ + "' sent " +
                                                    std::string(frame_type_name(frame_type(f))) +
                                                    " before proving its secret (an auth frame after the welcome)"};
  }
  const auto key = options_.keys->stored_key(rig_id_);
  if (!key) {
    throw Violation{ErrorCode::unauthenticated,
                    "rig '" + rig_id_ + "' is not registered: an admin registers it with POST /api/v1/rigs"};
  }
  if (!verify_rig_proof(*key, rig_id_, nonce_, auth->proof)) {
    throw Violation{ErrorCode::unauthenticated, "rig '" + rig_id_ + "': the proof does not match its secret"};
  }
  verified_key_ = *key;
  stage_ = Stage::streaming;
  out.authenticated = true;
}

// A secret replaced (a leak, a lost rig) cuts off the connections that proved the
// old one at their next point, not only new ones: the key is looked up again.
void IngestSession::check_secret_unchanged() const {
  if (options_.keys == nullptr) return;
  const auto key = options_.keys->stored_key(rig_id_);
  if (!key || *key != verified_key_) {
    throw Violation{ErrorCode::unauthenticated, "rig '" + rig_id_ +
                                                    "': its secret was replaced since this connection proved it; "
                                                    "reconnect with the new one"};
  }
}

void IngestSession::handle(Frame&& f, Output& out) {
  if (stage_ == Stage::hello) return on_hello(f, out);
  if (stage_ == Stage::auth) return on_auth(f, out);
  std::visit(
      [&](auto& frame) {
        using T = std::decay_t<decltype(frame)>;
        if constexpr (std::is_same_v<T, PointBegin>) {
          on_begin(frame, out);
        } else if constexpr (std::is_same_v<T, SampleBlock>) {
          on_block(std::move(frame));  // its samples are moved, never copied
        } else if constexpr (std::is_same_v<T, Tunnel>) {
          on_tunnel(frame);
        } else if constexpr (std::is_same_v<T, PointEnd>) {
          on_end(frame, out);
        } else if constexpr (std::is_same_v<T, Hello>) {
          throw Violation{ErrorCode::malformed, "a second hello on the connection"};
        } else if constexpr (std::is_same_v<T, Auth>) {
          throw Violation{ErrorCode::malformed, "a second auth on the connection"};
        } else {
          throw Violation{ErrorCode::malformed,
                          "a rig does not send " + std::string(frame_type_name(frame_type(f))) + " frames"};
        }
      },
      f);
}

void IngestSession::on_begin(const PointBegin& b, Output&) {
  // A begin while a point is open: the rig started that point over (or moved on
  // after losing it); what was buffered is dropped, it was never acknowledged.
  drop_current();
  check_secret_unchanged();
  const auto a = sink_.admit(rig_id_, b);
  if (a.kind == PointSink::Admission::Kind::refuse) throw Violation{a.code, a.message};
  Current c;
  c.point.begin = b;
  c.already_stored = a.kind == PointSink::Admission::Kind::already_stored;
  c.test_point_id = a.test_point_id;
  current_ = std::move(c);
}

void IngestSession::check_current(std::uint64_t run, std::uint32_t point, const char* frame) const {
  if (!current_) {
    throw Violation{ErrorCode::unknown_point,
                    std::string(frame) + " for " + point_name(run, point) + " without a point begin"};
  }
  const auto& b = current_->point.begin;
  if (b.run_id != run || b.point != point) {
    throw Violation{ErrorCode::unknown_point, std::string(frame) + " for " + point_name(run, point) + " while " +
                                                  point_name(b.run_id, b.point) + " is open"};
  }
}

void IngestSession::on_block(SampleBlock&& b) {
  check_current(b.run_id, b.point, "sample block");
  auto& c = *current_;
  if (b.block < c.next_block) return;  // resent: already have it
  if (b.block > c.next_block) {
    throw Violation{ErrorCode::out_of_order, "sample block " + std::to_string(b.block) + " of " +
                                                 point_name(b.run_id, b.point) + " arrived before block " +
                                                 std::to_string(c.next_block)};
  }
  if (!c.already_stored) hold(b.samples.size() * sizeof(float) + sizeof(SampleBlock), b.run_id, b.point);
  ++c.next_block;
  c.samples += b.count();
  samples_ += b.count();
  if (!c.already_stored) c.point.blocks.push_back(std::move(b));
}

void IngestSession::on_tunnel(const Tunnel& t) {
  check_current(t.run_id, t.point, "tunnel record");
  hold(sizeof(Tunnel), t.run_id, t.point);
  current_->point.tunnel.push_back(t);
}

void IngestSession::on_end(const PointEnd& e, Output& out) {
  check_current(e.run_id, e.point, "point end");
  auto& c = *current_;
  if (e.blocks != c.next_block || e.samples != c.samples ||
      (!c.already_stored && e.tunnel_records != c.point.tunnel.size())) {
    throw Violation{ErrorCode::malformed, "point end of " + point_name(e.run_id, e.point) + " counts " +
                                              std::to_string(e.blocks) + " blocks, " + std::to_string(e.samples) +
                                              " samples and " + std::to_string(e.tunnel_records) + " tunnel records; " +
                                              std::to_string(c.next_block) + ", " + std::to_string(c.samples) +
                                              " and " + std::to_string(c.point.tunnel.size()) + " arrived"};
  }
  Ack ack;
  if (c.already_stored) {
    ack = {e.run_id, e.point, AckStatus::already_stored, c.test_point_id, "already stored"};
  } else {
    ack = sink_.complete(rig_id_, std::move(c.point));
  }
  drop_current();
  encode(ack, out.reply);
  ++out.points_acknowledged;
  if (ack.status == AckStatus::rejected) {
    failed_ = true;
    out.close = true;
    out.reason = ack.message;
  }
}

}  // namespace rotary::runs

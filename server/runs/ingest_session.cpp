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

}  // namespace

IngestSession::IngestSession(PointSink& sink, std::string peer, std::string server_name)
    : sink_(sink), peer_(std::move(peer)), server_name_(std::move(server_name)) {}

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
  encode(Error{code, message}, out.reply);
  out.close = true;
  out.reason = message;
}

void IngestSession::handle(Frame&& f, Output& out) {
  if (!greeted_) {
    const auto* hello = std::get_if<Hello>(&f);
    if (!hello) {
      throw Violation{ErrorCode::malformed,
                      "the first frame must be hello, not " + std::string(frame_type_name(frame_type(f)))};
    }
    if (hello->rig_id.empty() || hello->rig_id.size() > 64) {
      throw Violation{ErrorCode::malformed, "hello: the rig id must be 1 to 64 bytes"};
    }
    rig_id_ = hello->rig_id;
    greeted_ = true;
    encode(Welcome{server_name_}, out.reply);
    return;
  }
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
  current_.reset();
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
  ++c.next_block;
  c.samples += b.count();
  samples_ += b.count();
  if (c.samples > max_point_samples) {
    throw Violation{ErrorCode::too_long,
                    point_name(b.run_id, b.point) + " has more than " + std::to_string(max_point_samples) + " samples"};
  }
  if (!c.already_stored) c.point.blocks.push_back(std::move(b));
}

void IngestSession::on_tunnel(const Tunnel& t) {
  check_current(t.run_id, t.point, "tunnel record");
  if (current_->point.tunnel.size() >= 1'000'000) {
    throw Violation{ErrorCode::too_long, "over a million tunnel records in one point"};
  }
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
  current_.reset();
  encode(ack, out.reply);
  ++out.points_acknowledged;
  if (ack.status == AckStatus::rejected) {
    failed_ = true;
    out.close = true;
    out.reason = ack.message;
  }
}

}  // namespace rotary::runs

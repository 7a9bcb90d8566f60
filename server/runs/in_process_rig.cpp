#include "server/runs/in_process_rig.hpp"

#include <stdexcept>
#include <variant>
#include <vector>

namespace rotary::runs {

bool stream_in_process(PointSink& sink, const std::string& rig_hello, const acquisition::RigSimulator& sim,
                       std::size_t first_point, const Pace& pace) {
  IngestSession session(sink, {.peer = "in-process rig", .server_name = "rotaryd", .keys = nullptr});
  acquisition::Decoder replies;
  const auto feed = [&](std::span<const std::uint8_t> bytes) {
    auto out = session.feed(bytes);
    replies.feed(out.reply);
    while (auto f = replies.next()) {
      if (const auto* e = std::get_if<acquisition::Error>(&*f)) throw std::runtime_error(e->message);
    }
    if (out.close) throw std::runtime_error(out.reason);
  };
  feed(acquisition::encode(acquisition::Hello{rig_hello, "rotaryd simulated rig"}));
  // Frames are fed in batches of up to 256 KiB, and a point's end at once: the
  // session acknowledges a point when its end arrives.
  constexpr std::size_t batch_bytes = std::size_t{1} << 18;
  std::vector<std::uint8_t> buffer;
  for (std::size_t i = first_point; i < sim.point_count(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool streamed = sim.stream_point(
        i,
        [&](const acquisition::Frame& f) {
          acquisition::encode(f, buffer);
          if (buffer.size() >= batch_bytes || std::holds_alternative<acquisition::PointEnd>(f)) {
            feed(buffer);
            buffer.clear();
          }
        },
        [&](double t_s) { return pace(t0, t_s); });
    buffer.clear();
    if (!streamed) return false;
  }
  return true;
}

}  // namespace rotary::runs

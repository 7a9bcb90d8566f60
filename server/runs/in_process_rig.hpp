#pragma once
// rotaryd's own simulated rig: the frames acquisition's RigSimulator makes for a
// run, encoded as a TCP rig would send them and fed through an IngestSession into
// the sink, so that a simulated run goes through the very decoder, checks and
// reduction an external rig's stream does. No socket, no thread of its own: it
// streams on the caller's thread.
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

#include "acquisition/rig_simulator.hpp"
#include "server/runs/ingest_session.hpp"

namespace rotary::runs {

// Called before each frame batch with the time the point began and the frame's
// time within it: waits until then for a run paced as the tunnel would be, or only
// checks; false stops the stream (an abort, the daemon stopping).
using Pace = std::function<bool(std::chrono::steady_clock::time_point point_start, double t_s)>;

// Streams points first_point … of the simulator's run as rig `rig_hello`; false if
// `pace` stopped it. Throws what the sink refused (an error frame, a closed session).
bool stream_in_process(PointSink& sink, const std::string& rig_hello, const acquisition::RigSimulator& sim,
                       std::size_t first_point, const Pace& pace);

}  // namespace rotary::runs

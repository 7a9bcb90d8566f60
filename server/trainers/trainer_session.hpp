#pragma once
// A real-time trainer session (issue 17), sans-IO: the trainer stepped at frame_hz to
// the session time the caller gives (its own clock), the pilot's latest controls
// (any rate, the latest wins), freeze and reset to the spin entry, the history kept as
// a trainer flight's, and the frames it answers with. The WebSocket session and the
// clock that drive it are the network's; this is the Request → Response part.
#include <boost/json/array.hpp>
#include <boost/json/object.hpp>

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "analysis/trainer/sixdof_normal_flight.hpp"
#include "analysis/trainer/trainer_flight.hpp"
#include "server/simulations/history_codec.hpp"

namespace rotary::trainers {

struct TrainerSessionInputs {
  analysis::TrainerParameters parameters;
  std::optional<analysis::SixDofParameters> sixdof;  // a generated trainer's normal flight
  analysis::TrainerLoading loading;
  analysis::TrainerStart start;
  std::uint64_t seed = 1;
  double frame_hz = 60.0;
  double max_duration_s = 1800.0;   // 30 minutes, then the session ends
  double output_interval_s = 0.05;  // the history's rows
};

// closed: the pilot closed the socket; ended: POST …/end; timeout: the session's time
// limit; ground: the altitude reached zero; vanished: the pilot's client stopped
// answering; shutdown: the daemon stopped; expired: the ticket expired unused.
enum class SessionEnd { none, closed, ended, timeout, ground, vanished, shutdown, expired };
std::string_view session_end_name(SessionEnd e);

inline constexpr std::size_t max_control_frame_bytes = 1024;

class TrainerSession {
 public:
  // Throws std::invalid_argument (a start the model cannot fly: below the stall speed).
  explicit TrainerSession(TrainerSessionInputs in);
  TrainerSession(const TrainerSession&) = delete;
  TrainerSession& operator=(const TrainerSession&) = delete;

  // A control frame ({"stick_longitudinal", "stick_lateral", "rudder", "trim_deg",
  // "seq"}, any of them): applied from the next frame, whose state frame echoes the
  // seq as control_seq. Not JSON, out of range or too large:
  // the error frame to answer, naming the field; nothing changes.
  std::optional<boost::json::object> on_control(std::string_view text);

  // Steps whole frames up to the caller's time `now_s` less the time spent frozen
  // (none while frozen or ended); the number stepped. Ends the session at its time limit or the ground.
  std::size_t advance_to(double now_s);

  // {type: "state", t_s, phase, aoa_units, ias_kt, altitude_ft, vertical_speed_ft_min,
  //  heading_deg, pitch_deg, bank_deg, turn_needle, slip_ball, load_factor, turns,
  //  frozen, uncovered_controls, frame, controls: {…}, control_seq}
  [[nodiscard]] boost::json::object state_frame() const;

  // Freezing stops the session's clock too: frames resume from where they stopped,
  // not with a burst to catch up.
  void set_frozen(bool frozen, double now_s);
  [[nodiscard]] bool frozen() const { return frozen_; }
  // Back to the state and controls of the spin's entry (its first departure), the
  // clock going on; false before there was one.
  bool reset_to_entry();
  void end(SessionEnd why);
  [[nodiscard]] SessionEnd ended() const { return end_; }

  [[nodiscard]] const analysis::TrainerState& state() const { return state_; }
  [[nodiscard]] const analysis::PilotControls& controls() const { return controls_; }
  [[nodiscard]] std::size_t frames() const { return frames_; }
  // The session's history, as a trainer flight's rows (trainer columns set).
  [[nodiscard]] const std::vector<simulations::HistoryRow>& history() const { return history_; }
  // What the flight noted (phases, departure, the first recovery phase, uncovered
  // controls; its rows unused: history() has them).
  [[nodiscard]] const analysis::TrainerFlight& notes() const { return log_; }
  // The pilot's controls as they changed, each from the frame it was applied at:
  // a simulation request's `controls` knots (trim_deg only when it changed).
  [[nodiscard]] boost::json::array control_knots() const;
  [[nodiscard]] std::size_t resets() const { return resets_; }
  [[nodiscard]] double frozen_s() const { return paused_s_; }

 private:
  void record();
  void note_controls();

  TrainerSessionInputs in_;
  std::optional<analysis::SixDofNormalFlight> normal_;
  analysis::TrainerContext ctx_;
  analysis::TrainerState state_;
  analysis::PilotControls controls_;
  std::optional<std::uint64_t> seq_;          // of the controls_ received
  std::optional<std::uint64_t> applied_seq_;  // of the controls the last frame flew
  analysis::TrainerFlight log_;
  analysis::FlightNotes notes_;
  struct Knot {
    double t_s;
    analysis::PilotControls controls;
  };
  std::vector<Knot> knots_;
  std::size_t resets_ = 0;
  std::optional<analysis::TrainerState> entry_;  // at the first departure
  analysis::PilotControls entry_controls_;
  double frame_s_ = 1.0 / 60.0;
  std::size_t frames_ = 0;
  std::size_t frames_per_row_ = 3;
  double turns_ = 0.0;
  double vertical_speed_m_s_ = 0.0;
  bool frozen_ = false;
  double frozen_at_s_ = 0.0;
  double paused_s_ = 0.0;  // caller's time spent frozen
  SessionEnd end_ = SessionEnd::none;
  std::vector<simulations::HistoryRow> history_;
};

}  // namespace rotary::trainers

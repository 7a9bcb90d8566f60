#include "server/trainers/trainer_session.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/text/enum_names.hpp"
#include "server/json/field_reader.hpp"

namespace rotary::trainers {

std::string_view session_end_name(SessionEnd e) {
  constexpr analysis::EnumNames<SessionEnd, 8> names{{{{SessionEnd::none, "none"},
                                                       {SessionEnd::closed, "closed"},
                                                       {SessionEnd::ended, "ended"},
                                                       {SessionEnd::timeout, "timeout"},
                                                       {SessionEnd::ground, "ground"},
                                                       {SessionEnd::vanished, "vanished"},
                                                       {SessionEnd::shutdown, "shutdown"},
                                                       {SessionEnd::expired, "expired"}}}};
  return names.name(e);
}

namespace {

boost::json::object error_frame(const std::string& field, const std::string& detail) {
  return {{"type", "error"}, {"field", field}, {"detail", detail}};
}

bool same_controls(const analysis::PilotControls& a, const analysis::PilotControls& b) {
  return a.stick_longitudinal == b.stick_longitudinal && a.stick_lateral == b.stick_lateral && a.rudder == b.rudder &&
         a.trim_deg == b.trim_deg;
}

boost::json::object controls_json(const analysis::PilotControls& c) {
  return {{"stick_longitudinal", c.stick_longitudinal},
          {"stick_lateral", c.stick_lateral},
          {"rudder", c.rudder},
          {"trim_deg", c.trim_deg}};
}

// Sequence numbers stay exact in a JSON number (a double).
constexpr double max_seq = 9007199254740991.0;  // 2^53 - 1

}  // namespace

TrainerSession::TrainerSession(TrainerSessionInputs in) : in_(std::move(in)) {
  if (!(in_.frame_hz >= 10.0 && in_.frame_hz <= 240.0)) throw std::invalid_argument("frame_hz must be from 10 to 240");
  frame_s_ = 1.0 / in_.frame_hz;
  frames_per_row_ = static_cast<std::size_t>(std::max(1.0, std::round(in_.output_interval_s / frame_s_)));
  if (in_.sixdof) normal_.emplace(*in_.sixdof);
  ctx_ = {&in_.parameters, normal_ ? &*normal_ : nullptr, in_.loading};
  state_ = analysis::start_trainer(ctx_, in_.start, in_.seed);
  controls_.stick_longitudinal = state_.trim_stick;
  controls_.trim_deg = in_.start.trim_deg;
  record();
}

std::optional<boost::json::object> TrainerSession::on_control(std::string_view text) {
  if (text.size() > max_control_frame_bytes) {
    return error_frame("", "a control frame is at most " + std::to_string(max_control_frame_bytes) + " bytes");
  }
  try {
    const auto v = json::parse_json_text(text);
    json::FieldReader r(v, "");
    analysis::PilotControls next = controls_;
    const auto fraction = [&](std::string_view key, double& out) {
      if (const auto x = r.optional_number(key)) {
        if (!(*x >= -1.0 && *x <= 1.0))
          throw json::FieldError(r.path_of(key), "must be a fraction of full travel, -1 to 1");
        out = *x;
      }
    };
    fraction("stick_longitudinal", next.stick_longitudinal);
    fraction("stick_lateral", next.stick_lateral);
    fraction("rudder", next.rudder);
    if (const auto t = r.optional_number("trim_deg")) {
      const auto& g = in_.parameters.gearing;
      if (!(*t >= g.trim_min_deg && *t <= g.trim_max_deg)) {
        throw json::FieldError("trim_deg", "must be within the trim's travel");
      }
      next.trim_deg = *t;
    }
    std::optional<std::uint64_t> seq;
    if (const auto q = r.optional_number("seq")) {
      if (!(*q >= 0.0 && *q <= max_seq && std::floor(*q) == *q))
        throw json::FieldError("seq", "must be a whole number from 0 to 2^53 - 1");
      seq = static_cast<std::uint64_t>(*q);
    }
    r.finish();
    controls_ = next;
    if (seq) seq_ = seq;
    return std::nullopt;
  } catch (const json::FieldError& e) {
    return error_frame(e.field(), e.what());
  } catch (const json::SyntaxError& e) {
    return error_frame("", e.what());  // "malformed JSON at line L, column C: …"
  }
}

std::size_t TrainerSession::advance_to(double now_s) {
  std::size_t n = 0;
  // The frames owed, counted whole from the start: not from t_s, which sums rounding
  // errors (40 ns in 30 minutes) that would leave a frame due exactly now unstepped
  // now and stepped twice at the next call. A millionth of a frame early is on time.
  const double owed = std::floor((now_s - paused_s_) * in_.frame_hz + 1e-6);
  while (end_ == SessionEnd::none && !frozen_ && static_cast<double>(frames_) < owed) {
    const double altitude_before = state_.altitude_m;
    const analysis::TrainerPhase before = state_.phase;
    const bool normal_before = before == analysis::TrainerPhase::normal;
    note_controls();
    analysis::step_trainer(ctx_, state_, controls_, frame_s_);
    applied_seq_ = seq_;
    notes_.after_frame(state_, before, log_);
    if (state_.phase == analysis::TrainerPhase::recovery && !log_.recovery_at_s) log_.recovery_at_s = state_.t_s;
    vertical_speed_m_s_ = (state_.altitude_m - altitude_before) / frame_s_;
    if (state_.phase != analysis::TrainerPhase::normal || !normal_before)
      turns_ += state_.turn_rate_deg_s * frame_s_ / 360.0;
    if (normal_before && state_.phase == analysis::TrainerPhase::entry && !entry_) {
      entry_ = state_;
      entry_controls_ = controls_;
    }
    ++frames_;
    log_.frames = frames_;
    ++n;
    if (frames_ % frames_per_row_ == 0) record();
    if (state_.altitude_m <= 0.0) end(SessionEnd::ground);
    if (state_.t_s >= in_.max_duration_s) end(SessionEnd::timeout);
  }
  return n;
}

boost::json::object TrainerSession::state_frame() const {
  const auto& s = state_;
  const auto& k = in_.parameters.instruments;
  return {{"type", "state"},
          {"t_s", s.t_s},
          {"phase", analysis::trainer_phase_name(s.phase)},
          {"aoa_units", analysis::aoa_units(k, s.alpha_deg)},
          {"ias_kt", s.ias_kt},
          {"altitude_ft", s.altitude_m / analysis::m_per_ft},
          {"vertical_speed_ft_min", vertical_speed_m_s_ / analysis::m_per_ft * 60.0},
          {"heading_deg", s.psi_deg < 0.0 ? s.psi_deg + 360.0 : s.psi_deg},
          {"pitch_deg", s.theta_deg},
          {"bank_deg", s.phi_deg},
          {"turn_needle", analysis::turn_needle(k, s.turn_rate_deg_s)},
          // The ball moves away from the sideslip (a ball 15° of β from centre).
          {"slip_ball", std::clamp(-s.beta_deg / 15.0, -1.0, 1.0)},
          {"load_factor", s.load_factor},
          {"turns", turns_},
          {"frozen", frozen_},
          {"uncovered_controls", s.uncovered_controls},
          {"frame", frames_},
          {"controls", controls_json(controls_)},
          {"control_seq", applied_seq_ ? boost::json::value(*applied_seq_) : boost::json::value(nullptr)}};
}

// A knot where the controls the next frame flies differ from the last knot's: held
// until the frame before, then reached (a replay ramps between knots).
void TrainerSession::note_controls() {
  if (!knots_.empty() && same_controls(knots_.back().controls, controls_)) return;
  const double t = state_.t_s;
  if (!knots_.empty() && t - frame_s_ > knots_.back().t_s + 1e-9)
    knots_.push_back({t - frame_s_, knots_.back().controls});
  if (!knots_.empty() && t <= knots_.back().t_s + 1e-9) {
    knots_.back().controls = controls_;
    return;
  }
  knots_.push_back({t, controls_});
}

boost::json::array TrainerSession::control_knots() const {
  boost::json::array out;
  double trim = in_.start.trim_deg;
  for (const auto& k : knots_) {
    boost::json::object o{{"t_s", k.t_s},
                          {"stick_longitudinal", k.controls.stick_longitudinal},
                          {"stick_lateral", k.controls.stick_lateral},
                          {"rudder", k.controls.rudder}};
    if (k.controls.trim_deg != trim || out.empty()) o["trim_deg"] = k.controls.trim_deg;
    trim = k.controls.trim_deg;
    out.push_back(std::move(o));
  }
  return out;
}

void TrainerSession::set_frozen(bool frozen, double now_s) {
  if (frozen == frozen_) return;
  if (frozen) {
    frozen_at_s_ = now_s;
  } else {
    // In whole frames: the frames stay due at the caller's ticks.
    paused_s_ += std::round(std::max(0.0, now_s - frozen_at_s_) * in_.frame_hz) / in_.frame_hz;
  }
  frozen_ = frozen;
}

bool TrainerSession::reset_to_entry() {
  if (!entry_ || end_ != SessionEnd::none) return false;
  analysis::TrainerState again = *entry_;
  analysis::shift_trainer_time(again, state_.t_s - entry_->t_s);
  state_ = again;
  controls_ = entry_controls_;
  turns_ = 0.0;
  ++resets_;
  log_.events.push_back({state_.t_s, "reset", "the instructor reset the flight to the spin's entry"});
  record();
  return true;
}

void TrainerSession::end(SessionEnd why) {
  if (end_ != SessionEnd::none) return;
  end_ = why;
  record();
}

void TrainerSession::record() {
  if (!history_.empty() && history_.back()[0] >= state_.t_s) return;  // one row a time
  history_.push_back(simulations::row_of(analysis::trainer_row(state_, controls_, in_.parameters)));
}

}  // namespace rotary::trainers

#include "server/trainers/trainer_session.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/text/enum_names.hpp"
#include "server/json/field_reader.hpp"

namespace rotary::trainers {

std::string_view session_end_name(SessionEnd e) {
  constexpr analysis::EnumNames<SessionEnd, 5> names{{{{SessionEnd::none, "none"},
                                                       {SessionEnd::closed, "closed"},
                                                       {SessionEnd::ended, "ended"},
                                                       {SessionEnd::timeout, "timeout"},
                                                       {SessionEnd::ground, "ground"}}}};
  return names.name(e);
}

namespace {

boost::json::object error_frame(const std::string& field, const std::string& detail) {
  return {{"type", "error"}, {"field", field}, {"detail", detail}};
}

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
    r.finish();
    controls_ = next;
    return std::nullopt;
  } catch (const json::FieldError& e) {
    return error_frame(e.field(), e.what());
  } catch (const json::SyntaxError& e) {
    return error_frame("", "not JSON at line " + std::to_string(e.line()) + ", column " + std::to_string(e.column()) +
                               ": " + e.what());
  }
}

std::size_t TrainerSession::advance_to(double now_s) {
  std::size_t n = 0;
  const double until_s = now_s - paused_s_;
  while (end_ == SessionEnd::none && !frozen_ && state_.t_s + frame_s_ <= until_s + 1e-9) {
    const double altitude_before = state_.altitude_m;
    const bool normal_before = state_.phase == analysis::TrainerPhase::normal;
    analysis::step_trainer(ctx_, state_, controls_, frame_s_);
    vertical_speed_m_s_ = (state_.altitude_m - altitude_before) / frame_s_;
    if (state_.phase != analysis::TrainerPhase::normal || !normal_before)
      turns_ += state_.turn_rate_deg_s * frame_s_ / 360.0;
    if (normal_before && state_.phase == analysis::TrainerPhase::entry && !entry_) {
      entry_ = state_;
      entry_controls_ = controls_;
    }
    ++frames_;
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
          {"uncovered_controls", s.uncovered_controls}};
}

void TrainerSession::set_frozen(bool frozen, double now_s) {
  if (frozen == frozen_) return;
  if (frozen) {
    frozen_at_s_ = now_s;
  } else {
    paused_s_ += std::max(0.0, now_s - frozen_at_s_);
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

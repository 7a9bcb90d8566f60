#include "server/runs/admission.hpp"

#include <algorithm>
#include <cmath>

namespace rotary::runs {
namespace {

using acquisition::ErrorCode;
using acquisition::PointKind;
using Kind = PointSink::Admission::Kind;

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

std::string run_name(const acquisition::PointBegin& b) { return "run " + std::to_string(b.run_id); }

PointSink::Admission refuse(ErrorCode code, std::string message) { return {Kind::refuse, code, std::move(message), 0}; }

}  // namespace

std::string expected_rig_id(const store::RunRecord& run) {
  return run.source == store::RunSource::simulated ? run.rig + "@in-process" : run.rig;
}

PointSink::Admission check_point_begin(const store::RunRecord& run, const acquisition::RunSpec& spec,
                                       std::int64_t points_done, const std::string& rig_id,
                                       const acquisition::PointBegin& b) {
  const std::string name = run_name(b);
  if (expected_rig_id(run) != rig_id) {
    return refuse(ErrorCode::unknown_run, name + " is for rig '" + expected_rig_id(run) + "', not '" + rig_id + "'");
  }
  if (b.point >= run.points_total) {
    return refuse(ErrorCode::unknown_point, name + " has " + std::to_string(run.points_total) +
                                                " points; there is no point " + std::to_string(b.point));
  }
  // The set-point must be the one the run asked for: point 0 is the zero reading,
  // and so is the last when the run has a closing zero.
  acquisition::SetPoint want{};
  PointKind kind = PointKind::zero;
  if (b.point > 0 && !acquisition::is_closing_zero(spec, b.point)) {
    want = acquisition::matrix_points(spec)[b.point - 1];
    kind = spec.kind;
  }
  if (b.kind != kind || !same(b.alpha_deg, want.alpha_deg) || !same(b.beta_deg, want.beta_deg) ||
      !same(b.omega_b_2v, want.omega_b_2v) || !same(b.de_deg, spec.controls.de_deg) ||
      !same(b.da_deg, spec.controls.da_deg) || !same(b.dr_deg, spec.controls.dr_deg)) {
    return refuse(ErrorCode::unknown_point,
                  "point " + std::to_string(b.point) + " of " + name + " is α " + std::to_string(want.alpha_deg) +
                      "°, β " + std::to_string(want.beta_deg) + "°, Ω̄ " + std::to_string(want.omega_b_2v) +
                      " at the run's controls; the rig sent another set-point");
  }
  if (b.point < points_done) return {Kind::already_stored, {}, {}, 0};
  if (b.point > points_done) {
    return refuse(ErrorCode::out_of_order,
                  name + " needs point " + std::to_string(points_done) + " next, not " + std::to_string(b.point));
  }
  return {Kind::accept, {}, {}, 0};
}

PointSink::Admission check_point_begin_idle(const store::RunRecord& run, const std::string& rig_id,
                                            const acquisition::PointBegin& b) {
  if (b.point < run.points_done && expected_rig_id(run) == rig_id) return {Kind::already_stored, {}, {}, 0};
  return refuse(ErrorCode::unknown_run, run_name(b) + " is " + std::string(store::name(run.state)) + ", not running");
}

}  // namespace rotary::runs

// Which point a rig may begin: its own run's, at the set-point asked for, the next
// one to store; an earlier one again is acknowledged, not stored twice.
#include <gtest/gtest.h>

#include "server/runs/admission.hpp"

using namespace rotary;
using Kind = runs::PointSink::Admission::Kind;
using acquisition::ErrorCode;

namespace {

acquisition::RunSpec admission_spec() {
  acquisition::RunSpec s;
  s.kind = acquisition::PointKind::wind_on;
  s.controls = {-20.0, 0.0, -30.0};
  s.alpha_deg = {10.0, 20.0};
  s.beta_deg = {0.0};
  s.omega_b_2v = {0.0, 0.2};
  s.rig = "tunnel-a";
  s.external = true;
  return s;
}

store::RunRecord admission_run(store::RunSource source = store::RunSource::external) {
  store::RunRecord r;
  r.id = 5;
  r.rig = "tunnel-a";
  r.source = source;
  r.state = store::RunState::running;
  r.points_total = static_cast<std::int64_t>(acquisition::run_point_count(admission_spec()));
  return r;
}

// Point `seq` of the run as the rig should begin it: 0 is the zero reading, and so is
// 5, the closing zero after the four set-points.
acquisition::PointBegin begin_of(std::uint32_t seq) {
  acquisition::PointBegin b;
  b.run_id = 5;
  b.point = seq;
  const auto s = admission_spec();
  b.de_deg = s.controls.de_deg;
  b.da_deg = s.controls.da_deg;
  b.dr_deg = s.controls.dr_deg;
  if (seq == 0 || seq == 5) {
    b.kind = acquisition::PointKind::zero;
    return b;
  }
  const auto p = acquisition::matrix_points(s)[seq - 1];
  b.kind = s.kind;
  b.alpha_deg = p.alpha_deg;
  b.beta_deg = p.beta_deg;
  b.omega_b_2v = p.omega_b_2v;
  return b;
}

}  // namespace

TEST(Admission, TheNextPointOfTheRigsOwnRunIsAccepted) {
  EXPECT_EQ(admission_run().points_total, 6);  // the zero, 2 α × 2 Ω̄, the closing zero
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 0, "tunnel-a", begin_of(0)).kind, Kind::accept);
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 3, "tunnel-a", begin_of(3)).kind, Kind::accept);
}

TEST(Admission, AnEarlierPointIsAlreadyStoredALaterOneOutOfOrder) {
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 3, "tunnel-a", begin_of(1)).kind,
            Kind::already_stored);
  const auto ahead = runs::check_point_begin(admission_run(), admission_spec(), 3, "tunnel-a", begin_of(4));
  EXPECT_EQ(ahead.kind, Kind::refuse);
  EXPECT_EQ(ahead.code, ErrorCode::out_of_order);
  EXPECT_EQ(ahead.message, "run 5 needs point 3 next, not 4");
}

TEST(Admission, AnotherRigOrTheInProcessRigsNameIsRefused) {
  const auto other = runs::check_point_begin(admission_run(), admission_spec(), 0, "tunnel-b", begin_of(0));
  EXPECT_EQ(other.kind, Kind::refuse);
  EXPECT_EQ(other.code, ErrorCode::unknown_run);
  // A simulated run is streamed by rotaryd's own rig only: a TCP rig naming the same
  // rig cannot slip points into it.
  const auto simulated = admission_run(store::RunSource::simulated);
  EXPECT_EQ(runs::expected_rig_id(simulated), "tunnel-a@in-process");
  EXPECT_EQ(runs::check_point_begin(simulated, admission_spec(), 0, "tunnel-a", begin_of(0)).kind, Kind::refuse);
  EXPECT_EQ(runs::check_point_begin(simulated, admission_spec(), 0, "tunnel-a@in-process", begin_of(0)).kind,
            Kind::accept);
}

TEST(Admission, APointTheRunDoesNotHaveOrAnotherSetPointIsRefused) {
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 4, "tunnel-a", begin_of(4)).kind, Kind::accept)
      << "the last set-point";
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 5, "tunnel-a", begin_of(5)).kind, Kind::accept)
      << "the closing zero";
  auto windy_closing = begin_of(4);
  windy_closing.point = 5;  // the closing zero is wind off, at rest
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 5, "tunnel-a", windy_closing).code,
            ErrorCode::unknown_point);
  auto b = begin_of(1);
  b.point = 6;
  const auto none = runs::check_point_begin(admission_run(), admission_spec(), 6, "tunnel-a", b);
  EXPECT_EQ(none.code, ErrorCode::unknown_point);
  EXPECT_EQ(none.message, "run 5 has 6 points; there is no point 6");
  for (const auto change : {+1e-6, -1e-6}) {
    auto moved = begin_of(2);
    moved.alpha_deg += change;
    const auto a = runs::check_point_begin(admission_run(), admission_spec(), 2, "tunnel-a", moved);
    EXPECT_EQ(a.code, ErrorCode::unknown_point) << change;
  }
  auto rudder = begin_of(2);
  rudder.dr_deg = 30.0;
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 2, "tunnel-a", rudder).kind, Kind::refuse);
  auto tare = begin_of(2);
  tare.kind = acquisition::PointKind::tare;
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 2, "tunnel-a", tare).kind, Kind::refuse);
  // The rounding of a set-point through text (1e-9 relative) is still the same point.
  auto rounded = begin_of(3);
  rounded.alpha_deg *= 1.0 + 1e-12;
  EXPECT_EQ(runs::check_point_begin(admission_run(), admission_spec(), 3, "tunnel-a", rounded).kind, Kind::accept);
}

TEST(Admission, ARunNobodyStreamsOnlyAcknowledgesWhatItHas) {
  auto r = admission_run();
  r.state = store::RunState::interrupted;
  r.points_done = 3;
  EXPECT_EQ(runs::check_point_begin_idle(r, "tunnel-a", begin_of(2)).kind, Kind::already_stored);
  const auto next = runs::check_point_begin_idle(r, "tunnel-a", begin_of(3));
  EXPECT_EQ(next.kind, Kind::refuse);
  EXPECT_EQ(next.message, "run 5 is interrupted, not running");
  EXPECT_EQ(runs::check_point_begin_idle(r, "tunnel-b", begin_of(2)).kind, Kind::refuse);
}

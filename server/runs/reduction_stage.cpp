#include "server/runs/reduction_stage.hpp"

#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <cmath>
#include <stdexcept>

#include "server/runs/run_json.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/require.hpp"

namespace rotary::runs {
namespace {

using acquisition::PointKind;
using acquisition::Vector6;

store::Six six_of(const Vector6& v) { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }
Vector6 vector_of(const store::Six& s) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = s[static_cast<std::size_t>(i)];
  return v;
}

store::RunPointKind stored_kind(PointKind k) {
  switch (k) {
    case PointKind::zero:
      return store::RunPointKind::zero;
    case PointKind::tare:
      return store::RunPointKind::tare;
    case PointKind::wind_on:
      break;
  }
  return store::RunPointKind::wind_on;
}

PointKind wire_kind(store::RunPointKind k) {
  switch (k) {
    case store::RunPointKind::zero:
      return PointKind::zero;
    case store::RunPointKind::tare:
      return PointKind::tare;
    case store::RunPointKind::wind_on:
      break;
  }
  return PointKind::wind_on;
}

acquisition::AccumulatedPoint accumulate(const CompletedPoint& p, double saturation_mv_v) {
  acquisition::PointAccumulator acc(p.begin, saturation_mv_v);
  for (const auto& b : p.blocks) acc.add(b);
  for (const auto& t : p.tunnel) acc.add(t);
  return acc.finish();
}

// The middle of a point's window on the run's clock (none when the rig gave no time).
std::optional<double> middle_t_run_s(const acquisition::PointBegin& b, const acquisition::AccumulatedPoint& data) {
  if (!std::isfinite(b.window_t_run_s) || data.slices.empty()) return std::nullopt;
  return b.window_t_run_s + acquisition::window_middle_s(data);
}

// The reduction of one point's accumulated data with the context, without storing anything.
StoredOutcome reduce(const RunContext& ctx, const CompletedPoint& p, const acquisition::AccumulatedPoint& data) {
  StoredOutcome out;
  auto& rp = out.run_point;
  rp.run_id = ctx.run.id;
  rp.seq = p.begin.point;
  rp.kind = stored_kind(p.begin.kind);
  rp.alpha_deg = p.begin.alpha_deg;
  rp.beta_deg = p.begin.beta_deg;
  rp.omega_b_2v = p.begin.omega_b_2v;
  rp.omega_rad_s = p.begin.omega_rad_s;
  rp.slices = static_cast<std::int64_t>(data.slices.size());
  rp.samples = static_cast<std::int64_t>(data.samples);
  rp.q_pa = data.q_pa;
  rp.velocity_m_s = data.velocity_m_s;
  rp.t_run_s = middle_t_run_s(p.begin, data);
  if (p.begin.kind == PointKind::zero) {
    out.zero = acquisition::zero_reading(p.begin, data);
    rp.bridges = six_of(out.zero->bridges);
    if (data.saturated_samples > 0) rp.flags |= acquisition::flag_saturated;
    return out;
  }
  Vector6 mean = Vector6::Zero();
  for (const auto& s : data.slices) mean += s.mean_bridges;
  if (!data.slices.empty()) mean /= static_cast<double>(data.slices.size());
  rp.bridges = six_of(mean);
  acquisition::ReductionInputs in{p.begin, data, ctx.zeros, ctx.calibration, ctx.model, std::nullopt, ctx.limits};
  if (p.begin.kind == PointKind::wind_on) {
    in.tare = acquisition::match_tare(ctx.tares, p.begin.alpha_deg, p.begin.beta_deg, p.begin.omega_rad_s);
  }
  const auto r = acquisition::reduce_point(in);
  rp.flags = r.flags;
  rp.loads = six_of(r.loads);
  rp.load_uncertainty = six_of(r.load_uncertainty);
  out.point = r.point;
  return out;
}

// A stored zero point as a reading (its time, when the rig gave one).
acquisition::ZeroReading reading_of(const store::RunPointRecord& p) {
  acquisition::ZeroReading z;
  z.bridges = vector_of(p.bridges);
  if (p.t_run_s) z.t_run_s = *p.t_run_s;
  return z;
}

}  // namespace

RunContext load_run_context(store::Connection& c, store::Id run_id) {
  RunContext ctx;
  const auto run = store::find_run(c, run_id);
  ctx.run = store::require(run, "run", run_id);
  ctx.spec = acquisition::run_spec_from_json(boost::json::parse(run->spec_json));
  const auto cfg = store::find_configuration(c, run->configuration_id);
  const auto aircraft = store::find_aircraft(c, run->aircraft_id);
  if (!cfg || !aircraft) throw std::runtime_error("the configuration of run " + std::to_string(run_id) + " is gone");
  ctx.model = model_geometry_of(cfg->model_json, aircraft->reference);
  const acquisition::RigCharacteristics simulated;  // a new rig starts with the simulated balance's calibration
  const auto rig =
      store::find_rig(c, run->rig)
          .value_or(store::RigRecord{run->rig, boost::json::serialize(acquisition::to_json(simulated.balance)),
                                     simulated.saturation_mv_v, "", std::nullopt});
  ctx.calibration = acquisition::calibration_from_json(boost::json::parse(rig.calibration_json));
  ctx.saturation_mv_v = rig.saturation_mv_v;
  if (const auto zero = store::find_run_point(c, run_id, 0); zero && zero->kind == store::RunPointKind::zero) {
    ctx.zeros.opening = reading_of(*zero);
  }
  if (ctx.spec.closing_zero) {
    const auto closing =
        store::find_run_point(c, run_id, static_cast<std::int64_t>(acquisition::matrix_point_count(ctx.spec)) + 1);
    if (closing && closing->kind == store::RunPointKind::zero) ctx.zeros.closing = reading_of(*closing);
  }
  if (run->kind == store::RunKind::wind_on) {
    for (const auto& t : store::tare_points(c, run->configuration_id)) {
      ctx.tares.push_back({t.alpha_deg, t.beta_deg, t.omega_rad_s, vector_of(t.loads), vector_of(t.load_uncertainty)});
    }
  }
  return ctx;
}

StoredOutcome reduce_and_store(store::Connection& c, const RunContext& ctx, const CompletedPoint& p, bool keep_raw) {
  StoredOutcome out = reduce(ctx, p, accumulate(p, ctx.saturation_mv_v));
  auto& rp = out.run_point;
  rp.id = store::insert_run_point(c, rp);
  if (keep_raw) {
    for (const auto& b : p.blocks) store::insert_raw_block(c, rp.id, {b.block, b.t0_s, b.samples});
    std::vector<double> tunnel;
    tunnel.reserve(p.tunnel.size() * 5);
    for (const auto& t : p.tunnel)
      tunnel.insert(tunnel.end(), {t.t_s, t.q_pa, t.velocity_m_s, t.density_kg_m3, t.temperature_k});
    store::insert_raw_tunnel(c, rp.id, tunnel);
  }
  if (out.point && ctx.run.dataset_id) {
    const std::string source = "run " + std::to_string(ctx.run.id) + ", point " + std::to_string(rp.seq);
    const store::NewPoint np{&*out.point, source, std::nullopt, rp.id, rp.flags};
    const auto ids = store::insert_points(c, *ctx.run.dataset_id, std::span(&np, 1));
    rp.test_point_id = ids.front();
    store::link_test_point(c, rp.id, ids.front());
  }
  return out;
}

RereductionSummary rereduce_run(store::Connection& c, store::Id run_id) {
  // Both zeros as stored: the closing one comes last in the run, and every point
  // before it is measured against the zero interpolated between the two.
  RunContext ctx = load_run_context(c, run_id);
  RereductionSummary summary;
  for (const auto& stored : store::list_run_points(c, run_id)) {
    CompletedPoint p;
    p.begin.run_id = static_cast<std::uint64_t>(run_id);
    p.begin.point = static_cast<std::uint32_t>(stored.seq);
    p.begin.kind = wire_kind(stored.kind);
    p.begin.alpha_deg = stored.alpha_deg;
    p.begin.beta_deg = stored.beta_deg;
    p.begin.omega_b_2v = stored.omega_b_2v;
    p.begin.omega_rad_s = stored.omega_rad_s;
    p.begin.de_deg = ctx.run.controls.de_deg;
    p.begin.da_deg = ctx.run.controls.da_deg;
    p.begin.dr_deg = ctx.run.controls.dr_deg;
    p.begin.sample_rate_hz = ctx.spec.sample_rate_hz;
    p.begin.revolutions = stored.omega_rad_s != 0.0 ? ctx.spec.revolutions : 0;
    const bool have_raw = store::for_each_raw_block(c, stored.id, [&](const store::RawBlockView& b) {
      acquisition::SampleBlock blk;
      blk.run_id = p.begin.run_id;
      blk.point = p.begin.point;
      blk.block = b.block;
      blk.t0_s = b.t0_s;
      blk.samples.assign(b.samples.begin(), b.samples.end());
      p.blocks.push_back(std::move(blk));
    });
    if (!have_raw) {
      ++summary.without_raw;
      continue;
    }
    const auto tunnel = store::raw_tunnel(c, stored.id);
    for (std::size_t i = 0; i + 5 <= tunnel.size(); i += 5) {
      p.tunnel.push_back(
          {p.begin.run_id, p.begin.point, tunnel[i], tunnel[i + 1], tunnel[i + 2], tunnel[i + 3], tunnel[i + 4]});
    }
    const auto data = accumulate(p, ctx.saturation_mv_v);
    // The stored time is the window's middle; the reduction wants its start.
    if (stored.t_run_s && !data.slices.empty()) {
      p.begin.window_t_run_s = *stored.t_run_s - acquisition::window_middle_s(data);
    }
    const StoredOutcome again = reduce(ctx, p, data);
    store::update_run_point(c, stored.id, again.run_point.flags, again.run_point.loads,
                            again.run_point.load_uncertainty);
    if (again.point && stored.test_point_id)
      store::update_point(c, *stored.test_point_id, *again.point, again.run_point.flags);
    ++summary.reduced;
    if (again.run_point.flags != 0) ++summary.flagged;
  }
  return summary;
}

}  // namespace rotary::runs

#include "server/runs/run_json.hpp"

#include <boost/json/parse.hpp>

#include "acquisition/reduction.hpp"
#include "acquisition/run_spec.hpp"
#include "server/json/json_text.hpp"

namespace rotary::runs {

void add_coefficients(boost::json::object& o, const analysis::TestPoint& p) {
  const auto& c = p.coefficients;
  o["CX"] = c.cx;
  o["CY"] = c.cy;
  o["CZ"] = c.cz;
  o["Cl"] = c.cl;
  o["Cm"] = c.cm;
  o["Cn"] = c.cn;
  o["CL"] = p.lift_drag.c_lift;
  o["CD"] = p.lift_drag.c_drag;
  if (p.uncertainty) {
    const auto& u = *p.uncertainty;
    o["uncertainty"] = {{"CX", u[0]}, {"CY", u[1]}, {"CZ", u[2]}, {"Cl", u[3]}, {"Cm", u[4]}, {"Cn", u[5]}};
  } else {
    o["uncertainty"] = nullptr;
  }
}

boost::json::array flag_list(std::uint32_t flags) {
  boost::json::array a;
  const std::string names = acquisition::flag_names(flags);
  std::size_t start = 0;
  while (start < names.size()) {
    auto comma = names.find(',', start);
    if (comma == std::string::npos) comma = names.size();
    a.emplace_back(names.substr(start, comma - start));
    start = comma + 1;
  }
  return a;
}

boost::json::array six(const store::Six& v) { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }

boost::json::object to_json(const store::RunRecord& r) {
  boost::json::object o{
      {"id", r.id},
      {"configuration_id", r.configuration_id},
      {"aircraft_id", r.aircraft_id},
      {"kind", store::name(r.kind)},
      {"state", store::name(r.state)},
      {"source", store::name(r.source)},
      {"rig", r.rig},
      {"controls", {{"de_deg", r.controls.de_deg}, {"da_deg", r.controls.da_deg}, {"dr_deg", r.controls.dr_deg}}},
      {"points_total", r.points_total},
      {"points_done", r.points_done},
      {"next_point", r.points_done < r.points_total ? boost::json::value(r.points_done) : nullptr},
      {"message", r.message},
      {"created_at", r.created_at}};
  o["dataset_id"] = json::or_null(r.dataset_id);
  o["started_by_token_id"] = json::or_null(r.token_id);
  o["started_at"] = json::or_null(r.started_at);
  o["finished_at"] = json::or_null(r.finished_at);
  return o;
}

boost::json::object to_json(const store::RunPointRecord& p) {
  boost::json::object o{{"run_id", p.run_id},
                        {"seq", p.seq},
                        {"kind", store::name(p.kind)},
                        {"alpha_deg", p.alpha_deg},
                        {"beta_deg", p.beta_deg},
                        {"omega_b_2v", p.omega_b_2v},
                        {"omega_rad_s", p.omega_rad_s},
                        {"flags", flag_list(p.flags)},
                        {"slices", p.slices},
                        {"samples", p.samples},
                        {"q_pa", p.q_pa},
                        {"velocity_m_s", p.velocity_m_s},
                        {"bridges_mv_v", six(p.bridges)},
                        {"loads", six(p.loads)},
                        {"load_uncertainty", six(p.load_uncertainty)},
                        {"stored_at", p.stored_at}};
  o["test_point_id"] = json::or_null(p.test_point_id);
  return o;
}

boost::json::object point_event(const StoredOutcome& out, const store::RunRecord& run) {
  boost::json::object ev = to_json(out.run_point);
  ev.erase("stored_at");
  ev["dataset_id"] = json::or_null(run.dataset_id);
  ev["points_done"] = out.run_point.seq + 1;
  ev["points_total"] = run.points_total;
  if (out.point) add_coefficients(ev, *out.point);
  return ev;
}

boost::json::object reduced_event(store::Id run_id, std::optional<store::Id> dataset_id,
                                  const RereductionSummary& summary) {
  return {{"run_id", run_id},
          {"dataset_id", json::or_null(dataset_id)},
          {"points_reduced", summary.reduced},
          {"points_without_raw", summary.without_raw}};
}

acquisition::ModelGeometry model_geometry_of(const std::optional<std::string>& model_json,
                                             const analysis::ReferenceGeometry& aircraft) {
  if (!model_json) return acquisition::default_model_geometry(aircraft);
  return acquisition::model_geometry_from_json(boost::json::parse(*model_json));
}

}  // namespace rotary::runs

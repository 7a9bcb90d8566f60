#include "analysis/aero/gtm_t2_model.hpp"

#include <array>
#include <utility>

#include "analysis/aero/oscillation_table.hpp"

namespace rotary::analysis {
namespace {

std::vector<BuildupTerm> gtm_t2_terms(const GtmT2Tables& t) {
  std::vector<BuildupTerm> terms;
  terms.push_back(parse_buildup_term(t.static_csv, 2, "static"));
  terms.push_back(parse_buildup_term(t.rotary_csv, 3, "rotary"));
  terms.push_back(parse_buildup_term(t.elevator_csv, 4, "elevator"));
  BuildupTerm rudder = parse_buildup_term(t.rudder_csv, 3, "rudder");
  rudder.mirror_when_positive = FlowVariable::dr_deg;  // tabulated for δr ≤ 0 only
  terms.push_back(std::move(rudder));
  terms.push_back(parse_buildup_term(t.right_aileron_csv, 3, "right aileron"));
  return terms;
}

}  // namespace

std::shared_ptr<const BuildupModel> make_gtm_t2_model(const GtmT2Tables& t) {
  return std::make_shared<const BuildupModel>(gtm_t2_terms(t));
}

std::shared_ptr<const BuildupModel> make_gtm_t2_simulation_model(const GtmT2Tables& t,
                                                                 const GtmT2OscillationTables& osc,
                                                                 OscillationOffsets offsets) {
  std::vector<BuildupTerm> terms = gtm_t2_terms(t);
  // Each CSV names its axes (alpha_deg, p_hat | q_hat | r_hat), so the term reads
  // the right FlowState field without being told here.
  const std::array<std::pair<std::string_view, const char*>, 3> tables = {{
      {osc.roll_csv, "roll rate (forced oscillation)"},
      {osc.pitch_csv, "pitch rate (forced oscillation)"},
      {osc.yaw_csv, "yaw rate (forced oscillation)"},
  }};
  for (const auto& [csv, name] : tables) {
    BuildupTerm term = parse_oscillation_table(csv, name).term;
    if (offsets == OscillationOffsets::removed) term = without_zero_rate_offset(std::move(term));
    terms.push_back(std::move(term));
  }
  return std::make_shared<const BuildupModel>(std::move(terms));
}

}  // namespace rotary::analysis

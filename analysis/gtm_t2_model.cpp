#include "analysis/gtm_t2_model.hpp"

namespace rotary::analysis {

std::shared_ptr<const BuildupModel> make_gtm_t2_model(const GtmT2Tables& t) {
  std::vector<BuildupTerm> terms;
  terms.push_back(parse_buildup_term(t.static_csv, 2, "static"));
  terms.push_back(parse_buildup_term(t.rotary_csv, 3, "rotary"));
  terms.push_back(parse_buildup_term(t.elevator_csv, 4, "elevator"));
  BuildupTerm rudder = parse_buildup_term(t.rudder_csv, 3, "rudder");
  rudder.mirror_when_positive = FlowVariable::dr_deg;  // tabulated for δr ≤ 0 only
  terms.push_back(std::move(rudder));
  terms.push_back(parse_buildup_term(t.right_aileron_csv, 3, "right aileron"));
  return std::make_shared<const BuildupModel>(std::move(terms));
}

}  // namespace rotary::analysis

#pragma once
// NASA's GTM T2 aerodynamic database as a build-up model, composed as the
// data/gtm-t2 README says: static(α,β) + rotary(α,β,Ω̄) + elevator(α,β,stab,δe) +
// rudder(α,β,δr) (positive δr by mirror symmetry) + right aileron(α,β,δa).
#include <memory>
#include <string_view>

#include "analysis/buildup_model.hpp"

namespace rotary::analysis {

struct GtmT2Tables {
  std::string_view static_csv;
  std::string_view rotary_csv;
  std::string_view elevator_csv;
  std::string_view rudder_csv;
  std::string_view right_aileron_csv;
};

std::shared_ptr<const BuildupModel> make_gtm_t2_model(const GtmT2Tables& tables);

}  // namespace rotary::analysis

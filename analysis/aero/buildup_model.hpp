#pragma once
// The component build-up model of an aerodynamic database: a base table plus
// increment tables, each over its own variables (α, β, Ω̄, a deflection, …) and
// giving some of the six coefficients, summed. GTM's database is of this form, and
// so is a model built from stored rotary-balance datasets.
#include <optional>
#include <string>
#include <vector>

#include "analysis/aero/aero_model.hpp"
#include "analysis/aero/grid_table.hpp"

namespace rotary::analysis {

struct BuildupTerm {
  std::string name;  // "static", "rotary", "rudder", …
  GridTable table;
  std::vector<FlowVariable> axes;    // what each table axis reads
  std::vector<Coefficient> outputs;  // what each table output adds to
  // A deflection tabulated on one side only (GTM's rudder: δr ≤ 0). For the other
  // side the term is evaluated at −δ and −β and its lateral outputs (CY, Cl, Cn)
  // change sign: the left-right mirror image of the aircraft.
  std::optional<FlowVariable> mirror_when_positive;
};

class BuildupModel final : public AeroModel {
 public:
  explicit BuildupModel(std::vector<BuildupTerm> terms);
  [[nodiscard]] BodyCoefficients coefficients(const FlowState& s) const override;
  // A table per term over its axes' tested ranges; a mirrored term covers both
  // signs of its deflection (and of β).
  [[nodiscard]] std::vector<TableEnvelope> envelope() const override;
  [[nodiscard]] const std::vector<BuildupTerm>& terms() const { return terms_; }

 private:
  std::vector<BuildupTerm> terms_;
};

// A term from a CSV whose axis columns are named after flow variables (alpha_deg,
// beta_deg, omega_b_2v, de_deg, da_deg or da_right_deg, dr_deg, stab_deg, p_hat,
// q_hat, r_hat) and output columns after coefficients (CX or dCX, …, Cn or dCn).
BuildupTerm parse_buildup_term(std::string_view csv, std::size_t axis_count, const std::string& name);

}  // namespace rotary::analysis

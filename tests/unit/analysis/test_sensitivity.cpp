// Sensitivity of the predicted modes to one mass-case parameter: the base value
// gives the base prediction exactly, every value is checked before any is computed,
// and the parameters are named as MassCase names its fields.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/aircraft/coefficient_table.hpp"
#include "analysis/prediction/sensitivity.hpp"
#include "tests/support/gtm_models.hpp"

using namespace rotary;
using namespace rotary::analysis;

namespace {

SpinPredictionInputs gtm_neutral() {
  return {test::gtm_table_points("rb_neutral.csv"), test::gtm_reference(), test::gtm_full_fuel()};
}

}  // namespace

TEST(Sensitivity, ParametersAreNamedAsTheMassCaseFields) {
  for (const auto p : {MassParameter::mass_kg, MassParameter::ixx_kg_m2, MassParameter::iyy_kg_m2,
                       MassParameter::izz_kg_m2, MassParameter::cg_x_frac_chord, MassParameter::altitude_m}) {
    EXPECT_EQ(mass_parameter_from_name(mass_parameter_name(p)), p);
    EXPECT_NE(mass_parameter_names().find(mass_parameter_name(p)), std::string_view::npos);
  }
  EXPECT_FALSE(mass_parameter_from_name("ixz_kg_m2")) << "Ixz is reported, not used by the method";
  EXPECT_FALSE(mass_parameter_from_name("mass"));
}

TEST(Sensitivity, TheBaseValueGivesTheBasePredictionAndAnotherMovesIt) {
  SensitivityInputs in;
  in.base = gtm_neutral();
  in.parameter = MassParameter::cg_x_frac_chord;
  const double base_cg = in.base.mass_case.cg_x_frac_chord;
  in.values = {base_cg, base_cg + 0.05};
  const auto results = mode_sensitivity(in);
  ASSERT_EQ(results.size(), 2u);
  const auto reference = predict_spins(in.base).modes;
  ASSERT_EQ(results[0].modes.size(), reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    EXPECT_EQ(results[0].modes[i].alpha_deg, reference[i].alpha_deg);
    EXPECT_EQ(results[0].modes[i].omega_b_2v, reference[i].omega_b_2v);
  }
  EXPECT_EQ(results[1].value, base_cg + 0.05);
  // 5 % of the chord aft changes Cm about the cg by Δ·CZ: a pitch equilibrium moves.
  bool moved = results[1].modes.size() != reference.size();
  for (std::size_t i = 0; !moved && i < reference.size(); ++i) {
    moved = std::abs(results[1].modes[i].omega_b_2v - reference[i].omega_b_2v) > 1e-6;
  }
  EXPECT_TRUE(moved);
}

TEST(Sensitivity, AValueThatMakesTheMassCaseInvalidIsNamedBeforeAnythingIsComputed) {
  SensitivityInputs in;
  in.base = gtm_neutral();
  in.parameter = MassParameter::izz_kg_m2;
  in.values = {7.5, 100.0, -1.0};  // 100 breaks the triangle inequality of the inertias
  try {
    mode_sensitivity(in);
    FAIL();
  } catch (const InvalidSensitivityValue& e) {
    EXPECT_EQ(e.index(), 1u);
    EXPECT_NE(std::string(e.what()).find("izz_kg_m2 100 makes the mass case invalid"), std::string::npos) << e.what();
  }
}

#include "analysis/prediction/sensitivity.hpp"

#include <array>
#include <string>
#include <utility>

#include "analysis/aircraft/validation.hpp"
#include "analysis/text/enum_names.hpp"
#include "analysis/text/number_text.hpp"

namespace rotary::analysis {
namespace {

constexpr EnumNames<MassParameter, 6> names{{{{MassParameter::mass_kg, "mass_kg"},
                                              {MassParameter::ixx_kg_m2, "ixx_kg_m2"},
                                              {MassParameter::iyy_kg_m2, "iyy_kg_m2"},
                                              {MassParameter::izz_kg_m2, "izz_kg_m2"},
                                              {MassParameter::cg_x_frac_chord, "cg_x_frac_chord"},
                                              {MassParameter::altitude_m, "altitude_m"}}}};

// The field of MassCase a parameter is, in the order of MassParameter.
constexpr std::array<double MassCase::*, 6> members{&MassCase::mass_kg,         &MassCase::ixx_kg_m2,
                                                    &MassCase::iyy_kg_m2,       &MassCase::izz_kg_m2,
                                                    &MassCase::cg_x_frac_chord, &MassCase::altitude_m};

double& member(MassCase& mc, MassParameter p) { return mc.*members[static_cast<std::size_t>(p)]; }

}  // namespace

std::string_view mass_parameter_name(MassParameter p) { return names.name(p); }

std::optional<MassParameter> mass_parameter_from_name(std::string_view name) { return names.value(name); }

std::string_view mass_parameter_names() {
  return "mass_kg, ixx_kg_m2, iyy_kg_m2, izz_kg_m2, cg_x_frac_chord or altitude_m";
}

std::vector<SensitivityResult> mode_sensitivity(const SensitivityInputs& in) {
  std::vector<SpinPredictionInputs> cases;
  cases.reserve(in.values.size());
  for (std::size_t i = 0; i < in.values.size(); ++i) {
    auto c = in.base;
    member(c.mass_case, in.parameter) = in.values[i];
    if (const auto problem = check_mass_case(c.mass_case)) {
      throw InvalidSensitivityValue(i, std::string(mass_parameter_name(in.parameter)) + " " +
                                           format_shortest(in.values[i]) +
                                           " makes the mass case invalid: " + problem->field + " " + problem->message);
    }
    cases.push_back(std::move(c));
  }
  std::vector<SensitivityResult> out;
  out.reserve(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) out.push_back({in.values[i], predict_spins(cases[i]).modes});
  return out;
}

}  // namespace rotary::analysis

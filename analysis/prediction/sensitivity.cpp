#include "analysis/prediction/sensitivity.hpp"

#include <array>
#include <string>
#include <utility>

#include "analysis/aircraft/validation.hpp"
#include "analysis/text/number_text.hpp"

namespace rotary::analysis {
namespace {

constexpr std::array<std::pair<MassParameter, std::string_view>, 6> names{{
    {MassParameter::mass_kg, "mass_kg"},
    {MassParameter::ixx_kg_m2, "ixx_kg_m2"},
    {MassParameter::iyy_kg_m2, "iyy_kg_m2"},
    {MassParameter::izz_kg_m2, "izz_kg_m2"},
    {MassParameter::cg_x_frac_chord, "cg_x_frac_chord"},
    {MassParameter::altitude_m, "altitude_m"},
}};

double& member(MassCase& mc, MassParameter p) {
  switch (p) {
    case MassParameter::mass_kg:
      return mc.mass_kg;
    case MassParameter::ixx_kg_m2:
      return mc.ixx_kg_m2;
    case MassParameter::iyy_kg_m2:
      return mc.iyy_kg_m2;
    case MassParameter::izz_kg_m2:
      return mc.izz_kg_m2;
    case MassParameter::cg_x_frac_chord:
      return mc.cg_x_frac_chord;
    case MassParameter::altitude_m:
      break;
  }
  return mc.altitude_m;
}

}  // namespace

std::string_view mass_parameter_name(MassParameter p) {
  for (const auto& [param, name] : names) {
    if (param == p) return name;
  }
  return "altitude_m";
}

std::optional<MassParameter> mass_parameter_from_name(std::string_view name) {
  for (const auto& [param, n] : names) {
    if (n == name) return param;
  }
  return std::nullopt;
}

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

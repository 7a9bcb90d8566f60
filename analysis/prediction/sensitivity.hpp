#pragma once
// How far a mass-case parameter may move before the predicted spin changes: the
// steady-spin prediction repeated with one parameter set to each of several values
// (the cg travel of a loading, an inertia estimate's error band).
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "analysis/prediction/spin_prediction.hpp"

namespace rotary::analysis {

enum class MassParameter { mass_kg, ixx_kg_m2, iyy_kg_m2, izz_kg_m2, cg_x_frac_chord, altitude_m };
std::string_view mass_parameter_name(MassParameter p);  // as the field of MassCase is named
std::optional<MassParameter> mass_parameter_from_name(std::string_view name);
// "mass_kg, ixx_kg_m2, …, cg_x_frac_chord or altitude_m", for error messages.
std::string_view mass_parameter_names();

struct SensitivityInputs {
  SpinPredictionInputs base;
  MassParameter parameter = MassParameter::cg_x_frac_chord;
  std::vector<double> values;
};

struct SensitivityResult {
  double value = 0.0;
  std::vector<SpinMode> modes;
};

// A value that makes the mass case invalid (a negative inertia, a cg off the chart).
class InvalidSensitivityValue : public std::invalid_argument {
 public:
  InvalidSensitivityValue(std::size_t index, const std::string& message)
      : std::invalid_argument(message), index_(index) {}
  [[nodiscard]] std::size_t index() const { return index_; }

 private:
  std::size_t index_;
};

// One result per value, in order. Every value is checked before anything is
// computed: throws InvalidSensitivityValue naming the first bad one.
std::vector<SensitivityResult> mode_sensitivity(const SensitivityInputs& in);

}  // namespace rotary::analysis

#include "analysis/atmosphere/atmosphere.hpp"

#include <cmath>

namespace rotary::analysis {

AtmosphereState isa(double h) {
  constexpr double g0 = 9.80665;
  constexpr double r_air = 287.05287;  // J/(kg K)
  constexpr double t0 = 288.15;
  constexpr double p0 = 101325.0;
  constexpr double lapse = -0.0065;  // K/m up to the tropopause
  constexpr double h_trop = 11000.0;
  AtmosphereState s;
  if (h <= h_trop) {
    s.temperature_k = t0 + lapse * h;
    s.pressure_pa = p0 * std::pow(s.temperature_k / t0, -g0 / (lapse * r_air));
  } else {
    const double t11 = t0 + lapse * h_trop;
    const double p11 = p0 * std::pow(t11 / t0, -g0 / (lapse * r_air));
    s.temperature_k = t11;  // isothermal to 20 km
    s.pressure_pa = p11 * std::exp(-g0 * (h - h_trop) / (r_air * t11));
  }
  s.density_kg_m3 = s.pressure_pa / (r_air * s.temperature_k);
  return s;
}

}  // namespace rotary::analysis

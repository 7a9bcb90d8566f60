#pragma once
// The International Standard Atmosphere, troposphere and lower stratosphere
// (ISO 2533: -1 km to 20 km, the altitudes mass cases allow).
namespace rotary::analysis {

struct AtmosphereState {
  double temperature_k = 0.0;
  double pressure_pa = 0.0;
  double density_kg_m3 = 0.0;
};

AtmosphereState isa(double altitude_m);

}  // namespace rotary::analysis

# What the numerics know of an aircraft: geometry, mass case, control setting, test
# point, coefficients in body and wind axes, plausibility checks, and the
# coefficient-table CSV of test points.
rotary_library(analysis_aircraft
  SOURCES
    coefficient_table.cpp
    coefficients.cpp
    validation.cpp
  PUBLIC rotary::analysis_text)

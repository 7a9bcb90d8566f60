# Steady-spin prediction (Bihrle & Barnhart's sequential method) and what is derived
# from it.
rotary_library(analysis_prediction
  SOURCES
    recovery.cpp
    sensitivity.cpp
    spin_grid.cpp
    spin_prediction.cpp
  PUBLIC rotary::analysis_aircraft rotary::analysis_atmosphere rotary::analysis_text)

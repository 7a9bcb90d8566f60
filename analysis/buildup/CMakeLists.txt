# Component build-up: which configuration adds which components, and their increments.
rotary_library(analysis_buildup
  SOURCES
    buildup.cpp
  PUBLIC rotary::analysis_aircraft)

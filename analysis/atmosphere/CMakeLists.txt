# The International Standard Atmosphere.
rotary_library(analysis_atmosphere
  SOURCES
    atmosphere.cpp)

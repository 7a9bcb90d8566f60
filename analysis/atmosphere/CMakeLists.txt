# The International Standard Atmosphere.
add_library(rotary_analysis_atmosphere
  atmosphere.cpp)
add_library(rotary::analysis_atmosphere ALIAS rotary_analysis_atmosphere)
target_include_directories(rotary_analysis_atmosphere PUBLIC "${PROJECT_SOURCE_DIR}")
rotary_configure_target(rotary_analysis_atmosphere)

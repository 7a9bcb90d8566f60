# Component build-up: which configuration adds which components, and their increments.
add_library(rotary_analysis_buildup
  buildup.cpp)
add_library(rotary::analysis_buildup ALIAS rotary_analysis_buildup)
target_include_directories(rotary_analysis_buildup PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_analysis_buildup PUBLIC rotary::analysis_aircraft)
rotary_configure_target(rotary_analysis_buildup)

# Steady-spin prediction (Bihrle & Barnhart's sequential method) and what is derived
# from it.
add_library(rotary_analysis_prediction
  recovery.cpp
  sensitivity.cpp
  spin_grid.cpp
  spin_prediction.cpp)
add_library(rotary::analysis_prediction ALIAS rotary_analysis_prediction)
target_include_directories(rotary_analysis_prediction PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_analysis_prediction PUBLIC rotary::analysis_aircraft rotary::analysis_atmosphere rotary::analysis_text)
rotary_configure_target(rotary_analysis_prediction)

# Text of the interchange formats: an RFC 4180 CSV reader, numbers to and from text.
add_library(rotary_analysis_text
  csv_reader.cpp
  number_text.cpp)
add_library(rotary::analysis_text ALIAS rotary_analysis_text)
target_include_directories(rotary_analysis_text PUBLIC "${PROJECT_SOURCE_DIR}")
rotary_configure_target(rotary_analysis_text)

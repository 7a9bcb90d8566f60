# Text of the interchange formats: an RFC 4180 CSV reader, numbers to and from text.
rotary_library(analysis_text
  SOURCES
    csv_reader.cpp
    number_text.cpp)

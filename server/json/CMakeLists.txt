# JSON for responses, events and input: text in the shortest round-trip number form,
# a member-by-member reader whose errors name the member, and the JSON of
# analysis/'s plain values.
rotary_library(json
  SOURCES
    analysis_json.cpp
    field_reader.cpp
    json_text.cpp
  PUBLIC rotary::analysis_aircraft Boost::json)

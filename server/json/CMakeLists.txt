# JSON for responses, events and input: text in the shortest round-trip number form,
# a member-by-member reader whose errors name the member, and the JSON of
# analysis/'s plain values.
add_library(rotary_json
  analysis_json.cpp
  field_reader.cpp
  json_text.cpp)
add_library(rotary::json ALIAS rotary_json)
target_include_directories(rotary_json PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_json PUBLIC rotary::analysis_aircraft Boost::json)
rotary_configure_target(rotary_json)

# JSON text in the shortest round-trip number form, for responses and events.
add_library(rotary_json_text json_text.cpp)
add_library(rotary::json_text ALIAS rotary_json_text)
target_include_directories(rotary_json_text PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_json_text PUBLIC Boost::json)
rotary_configure_target(rotary_json_text)

# Live events: a hub with a bounded queue per subscriber. No dependencies.
add_library(rotary_events event_hub.cpp)
add_library(rotary::events ALIAS rotary_events)
target_include_directories(rotary_events PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_events PUBLIC Threads::Threads)
rotary_configure_target(rotary_events)

# Live events: a hub with a bounded queue per subscriber. No dependencies.
rotary_library(events
  SOURCES event_hub.cpp
  PUBLIC Threads::Threads)

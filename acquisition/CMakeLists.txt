# The rig side: wire protocol, simulated rig, data reduction and the run
# specification shared with rotary-rig-sim. Depends on analysis/ and the embedded
# GTM data (and Eigen, Boost.CRC, Boost.Random, Boost.JSON).
add_library(rotary_acquisition
  balance.cpp
  protocol.cpp
  reduction.cpp
  rig_simulator.cpp
  run_spec.cpp)
add_library(rotary::acquisition ALIAS rotary_acquisition)
target_include_directories(rotary_acquisition PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_acquisition PUBLIC rotary::analysis rotary::gtm_data Eigen3::Eigen Boost::headers Boost::json)
rotary_configure_target(rotary_acquisition)

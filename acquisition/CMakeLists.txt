# The rig side: wire protocol, simulated rig and data reduction. Depends only on
# analysis/ (and Eigen, Boost.CRC, Boost.Random, all header-only).
add_library(rotary_acquisition
  balance.cpp
  protocol.cpp
  reduction.cpp
  rig_simulator.cpp)
add_library(rotary::acquisition ALIAS rotary_acquisition)
target_include_directories(rotary_acquisition PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_acquisition PUBLIC rotary::analysis Eigen3::Eigen Boost::headers)
rotary_configure_target(rotary_acquisition)

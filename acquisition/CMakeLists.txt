# The rig side: wire protocol, simulated rig, data reduction and the run
# specification shared with rotary-rig-sim. Depends on analysis/ and the embedded
# GTM data (and Eigen, Boost.CRC, Boost.Random, Boost.JSON).
rotary_library(acquisition
  SOURCES
    balance.cpp
    protocol.cpp
    reduction.cpp
    rig_simulator.cpp
    run_spec.cpp
  PUBLIC rotary::analysis rotary::gtm_data Eigen3::Eigen Boost::headers Boost::json)

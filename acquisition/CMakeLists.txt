# The rig side: wire protocol, simulated rig, data reduction and the run
# specification shared with rotary-rig-sim. Depends on analysis/ and the embedded
# GTM data (and Eigen, Boost.CRC, Boost.Random, Boost.JSON, and OpenSSL's libcrypto
# for the rigs' authentication).
#
# The wire protocol is a library of its own, depending on nothing but Boost.CRC and
# a header of analysis/text: the fuzzer builds it alone, under clang, in seconds.
rotary_library(protocol
  SOURCES protocol.cpp
  PUBLIC Boost::headers)
rotary_library(acquisition
  SOURCES
    balance.cpp
    reduction.cpp
    rig_auth.cpp
    rig_simulator.cpp
    run_spec.cpp
  PUBLIC rotary::protocol rotary::analysis rotary::gtm_data Eigen3::Eigen Boost::headers Boost::json
  PRIVATE OpenSSL::Crypto)

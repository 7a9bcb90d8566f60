add_executable(rotary-rig-sim main.cpp rig_link.cpp)
target_link_libraries(rotary-rig-sim PRIVATE rotary::cli rotary::acquisition rotary::store rotary::asio Boost::json)
rotary_configure_target(rotary-rig-sim)

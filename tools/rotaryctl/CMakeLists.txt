add_executable(rotaryctl cli.cpp commands.cpp main.cpp)
target_link_libraries(rotaryctl PRIVATE rotary::client Boost::json)
rotary_configure_target(rotaryctl)

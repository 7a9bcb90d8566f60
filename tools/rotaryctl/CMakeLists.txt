# What rotaryctl and rotary-rig-sim share: options, token discovery, the session.
add_library(rotary_cli cli.cpp)
add_library(rotary::cli ALIAS rotary_cli)
target_include_directories(rotary_cli PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_cli PUBLIC rotary::client Boost::json)
rotary_configure_target(rotary_cli)

add_executable(rotaryctl commands.cpp export_commands.cpp main.cpp run_commands.cpp simulation_commands.cpp
                         trainer_commands.cpp)
target_link_libraries(rotaryctl PRIVATE rotary::cli Boost::json)
rotary_configure_target(rotaryctl)

add_subdirectory(client)
add_subdirectory(rotaryctl)
add_subdirectory(rig-sim)

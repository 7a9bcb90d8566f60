# The blocking HTTP client shared by rotaryctl, the integration tests and benchmarks.
add_library(rotary_client http_client.cpp)
add_library(rotary::client ALIAS rotary_client)
target_include_directories(rotary_client PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_client PUBLIC rotary::asio)
rotary_configure_target(rotary_client)

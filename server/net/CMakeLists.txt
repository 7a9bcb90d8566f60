# Sockets: the io runtime and the HTTP front end (Beast, C++20 coroutines).
add_library(rotary_net
  acquisition_server.cpp
  http_server.cpp
  io_runtime.cpp)
add_library(rotary::net ALIAS rotary_net)
target_include_directories(rotary_net PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_net PUBLIC rotary::api rotary::runs rotary::asio spdlog::spdlog)
rotary_configure_target(rotary_net)

# Sockets: the io runtime, the listener both servers share, the HTTP front end and
# the rig port (Beast, C++20 coroutines). The only folder that includes Asio and Beast
# beyond their separate-compilation unit in server/asio.
add_library(rotary_net
  acquisition_server.cpp
  http_server.cpp
  http_session.cpp
  io_runtime.cpp
  listener.cpp)
add_library(rotary::net ALIAS rotary_net)
target_include_directories(rotary_net PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(rotary_net PUBLIC rotary::api rotary::runs rotary::asio spdlog::spdlog)
rotary_configure_target(rotary_net)

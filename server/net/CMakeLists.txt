# Sockets: the io runtime, the listener both servers share, the HTTP front end and
# the rig port (Beast, C++20 coroutines). The only folder that includes Asio and Beast
# beyond their separate-compilation unit in server/asio.
rotary_library(net
  SOURCES
    acquisition_server.cpp
    http_server.cpp
    http_session.cpp
    io_runtime.cpp
    listener.cpp
  PUBLIC rotary::api rotary::runs rotary::asio spdlog::spdlog)

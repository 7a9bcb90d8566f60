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
    websocket_session.cpp
  PUBLIC rotary::api rotary::runs rotary::asio spdlog::spdlog)
# The HTTP session is most of this folder's compile time (Beast's coroutine-driven
# parsers and serializers): on its own it compiles beside the rest of the folder
# instead of after it.
set_source_files_properties(http_session.cpp websocket_session.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

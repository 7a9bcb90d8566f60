# rotaryd's wiring: options, data directory, loggers, and the owner of every part.
rotary_library(daemon
  SOURCES
    app.cpp
    data_dir.cpp
    logging.cpp
    options.cpp
  PUBLIC rotary::net rotary::api rotary::runs rotary::store spdlog::spdlog
  PRIVATE Boost::program_options Boost::json)
target_compile_definitions(rotary_daemon
  PRIVATE ROTARY_VERSION="${PROJECT_VERSION}" ROTARY_DEFAULT_WEB_DIR="${PROJECT_SOURCE_DIR}/web/dist")

add_executable(rotaryd main.cpp)
target_link_libraries(rotaryd PRIVATE rotary::daemon)
rotary_configure_target(rotaryd)

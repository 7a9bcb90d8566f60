# rotaryd's wiring: options, data directory, loggers, and the owner of every part.
add_library(rotary_daemon
  app.cpp
  data_dir.cpp
  logging.cpp
  options.cpp)
add_library(rotary::daemon ALIAS rotary_daemon)
target_include_directories(rotary_daemon PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(rotary_daemon
  PRIVATE ROTARY_VERSION="${PROJECT_VERSION}" ROTARY_DEFAULT_WEB_DIR="${PROJECT_SOURCE_DIR}/web/dist")
target_link_libraries(rotary_daemon
  PUBLIC rotary::net rotary::api rotary::runs rotary::store spdlog::spdlog
  PRIVATE Boost::program_options Boost::json)
rotary_configure_target(rotary_daemon)

add_executable(rotaryd main.cpp)
target_link_libraries(rotaryd PRIVATE rotary::daemon)
rotary_configure_target(rotaryd)

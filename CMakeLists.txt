cmake_minimum_required(VERSION 3.25)
project(rotary VERSION 0.1.0 DESCRIPTION "Rotary-balance acquisition and on-line spin analysis" LANGUAGES CXX)

option(ROTARY_BUILD_TESTS "Build the unit and integration tests" ON)
option(ROTARY_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(ROTARY_WARNINGS_AS_ERRORS "Treat compiler warnings on our code as errors" ON)
option(ROTARY_SANITIZE "Build our targets with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RotaryTarget)
include(RotaryEmbed)

# Debian 12: libboost1.81-dev, libboost-json1.81-dev, libboost-program-options1.81-dev.
find_package(Boost 1.81 REQUIRED CONFIG COMPONENTS json program_options)
find_package(SQLite3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(schema)
add_subdirectory(data)
add_subdirectory(analysis)
add_subdirectory(acquisition)
add_subdirectory(server)
add_subdirectory(tools)

if(ROTARY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

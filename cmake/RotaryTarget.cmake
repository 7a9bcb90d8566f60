# Per-target settings: the language level, our warnings and the sanitizers are set
# on each of our targets, never globally, so third-party code is left alone.
#
# ROTARY_UNITY_BUILD compiles each target's sources in batches of up to 8 (CMake's
# unity build): the headers every file of a folder includes (Boost.JSON, spdlog,
# Beast, gtest) are parsed, and their templates instantiated and optimised, once
# per batch instead of once per file. On a 2-core machine it halves the build. A
# file's anonymous namespace is then shared with the others of its batch: names in
# it must not clash across the folder.
function(rotary_configure_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  if(ROTARY_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    # GCC warns of a type from an included file's anonymous namespace used as a base
    # (gtest fixtures in test files): in a batch every file is "included".
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
  endif()
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wimplicit-fallthrough)
  if(ROTARY_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(ROTARY_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
    # GCC 12 reports false "maybe uninitialized" inside libstdc++ (std::regex,
    # std::function) when the sanitizers change inlining.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

# Tests, tools and benchmarks use our settings but not -Werror on gtest/benchmark macros' quirks.
function(rotary_configure_test_target target)
  rotary_configure_target(${target})
  target_compile_options(${target} PRIVATE -Wno-sign-conversion)
endfunction()

# rotary_library(<name> SOURCES <files...> [PUBLIC <targets...>] [PRIVATE <targets...>])
# One folder's library: rotary_<name>, its alias rotary::<name>, the project root as
# its include directory (headers are included as "folder/file.hpp"), our settings.
function(rotary_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(rotary_${name} ${ARG_SOURCES})
  add_library(rotary::${name} ALIAS rotary_${name})
  target_include_directories(rotary_${name} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(rotary_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  rotary_configure_target(rotary_${name})
endfunction()

# Per-target settings: the language level, our warnings and the sanitizers are set
# on each of our targets, never globally, so third-party code is left alone.
function(rotary_configure_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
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

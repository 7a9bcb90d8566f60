# Built with clang only (the fuzz preset): libFuzzer with ASan and UBSan.
add_executable(fuzz_decoder fuzz_decoder.cpp)
target_link_libraries(fuzz_decoder PRIVATE rotary::protocol)
target_compile_options(fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_features(fuzz_decoder PRIVATE cxx_std_20)
# The decoder itself is instrumented too (the fuzz preset builds nothing else of
# it): its edges guide libFuzzer's coverage, and ASan and UBSan check the decoder's
# own code, not only the harness.
target_compile_options(rotary_protocol PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)

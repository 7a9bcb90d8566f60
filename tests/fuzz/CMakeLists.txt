# Built with clang only (the fuzz preset): libFuzzer with ASan and UBSan.
add_executable(fuzz_decoder fuzz_decoder.cpp)
target_link_libraries(fuzz_decoder PRIVATE rotary::acquisition)
target_compile_options(fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_features(fuzz_decoder PRIVATE cxx_std_20)

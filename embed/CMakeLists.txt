# Files compiled into the binary: the type the generated code of
# cmake/RotaryEmbed.cmake hands out (rotary_embed_files links this).
add_library(rotary_embed INTERFACE)
add_library(rotary::embed ALIAS rotary_embed)
target_include_directories(rotary_embed INTERFACE "${PROJECT_SOURCE_DIR}")
target_compile_features(rotary_embed INTERFACE cxx_std_20)

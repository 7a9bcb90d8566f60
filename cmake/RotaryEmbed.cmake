# rotary_embed_files(<target> NAMESPACE <ns> FUNCTION <fn> FILES <files...>)
# Builds a static library exposing
#   std::span<const rotary::EmbeddedFile> <ns>::<fn>();
# with the bytes of each file (in the order given), regenerated when a file changes.
set(ROTARY_EMBED_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/embed_files.cmake")

function(rotary_embed_files target)
  cmake_parse_arguments(ARG "" "NAMESPACE;FUNCTION" "FILES" ${ARGN})
  set(out "${CMAKE_CURRENT_BINARY_DIR}/${target}_embedded.cpp")
  set(abs_files "")
  foreach(f IN LISTS ARG_FILES)
    list(APPEND abs_files "${CMAKE_CURRENT_SOURCE_DIR}/${f}")
  endforeach()
  string(REPLACE ";" "|" files_arg "${abs_files}")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} "-DOUT=${out}" "-DNAMESPACE=${ARG_NAMESPACE}"
            "-DFUNCTION=${ARG_FUNCTION}" "-DFILES=${files_arg}" -P "${ROTARY_EMBED_SCRIPT}"
    DEPENDS ${abs_files} "${ROTARY_EMBED_SCRIPT}"
    COMMENT "Embedding ${target} files"
    VERBATIM)
  add_library(${target} STATIC "${out}")
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

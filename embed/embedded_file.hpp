#pragma once
// A file compiled into the binary (migrations, the OpenAPI document, the GTM tables):
// what cmake/RotaryEmbed.cmake's rotary_embed_files and rotary_embed_large_files make.
#include <span>
#include <string_view>

namespace rotary {

struct EmbeddedFile {
  std::string_view name;
  std::string_view content;
};

}  // namespace rotary

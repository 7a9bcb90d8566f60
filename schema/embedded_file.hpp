#pragma once
// A file compiled into the binary (migrations, the OpenAPI document, ...).
#include <span>
#include <string_view>

namespace rotary {

struct EmbeddedFile {
  std::string_view name;
  std::string_view content;
};

}  // namespace rotary

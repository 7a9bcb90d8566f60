#pragma once
// The GTM T2 files of data/gtm-t2/, as compiled into the binary.
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "embed/embedded_file.hpp"

namespace rotary::data {

std::span<const EmbeddedFile> gtm_t2_files();

// One of them by file name ("static.csv"); throws std::out_of_range if absent.
inline std::string_view gtm_t2_file(std::string_view name) {
  for (const auto& f : gtm_t2_files()) {
    if (f.name == name) return f.content;
  }
  throw std::out_of_range("no embedded GTM T2 file " + std::string(name));
}

}  // namespace rotary::data

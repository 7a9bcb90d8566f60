#include "server/api/assets.hpp"

#include <stdexcept>

namespace rotary::api {

std::string_view openapi_document() {
  for (const auto& f : api_asset_files()) {
    if (f.name == "openapi.json") return f.content;
  }
  throw std::logic_error("openapi.json is not embedded");
}

}  // namespace rotary::api

#pragma once
// Files of the API compiled into the binary.
#include <span>
#include <string_view>

#include "embed/embedded_file.hpp"

namespace rotary::api {

std::span<const EmbeddedFile> api_asset_files();
// server/api/openapi.json
std::string_view openapi_document();

}  // namespace rotary::api

#pragma once
// The schema migrations schema/NNNN_name.sql, in order, as compiled into the binary.
#include "embed/embedded_file.hpp"

namespace rotary::schema {

std::span<const EmbeddedFile> migration_files();

}  // namespace rotary::schema

#pragma once
// Writes a whole file so that readers see either the old content or the new, never half of it:
// PATH.tmp is written and closed, then renamed over PATH (docs/formats.md, "Atomic writes").
#include <filesystem>
#include <string_view>

#include "engine/util/result.h"

namespace headon::io {

Result<void> write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace headon::io

#pragma once
// Files appear under their final name only when complete: written to a temporary file in the
// same directory, flushed to disk, then renamed over the target. A crash at any instant leaves
// either the old file or the new one, never a truncated one.
#include <filesystem>
#include <string_view>

namespace drumdem {

void write_file_atomically(const std::filesystem::path& target, std::string_view contents);

}  // namespace drumdem

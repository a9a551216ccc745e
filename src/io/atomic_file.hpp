#pragma once
// Files appear under their final name only when complete: written to a temporary file in the
// same directory, flushed to disk, then renamed over the target. A crash at any instant leaves
// either the old file or the new one, never a truncated one. A write that fails (disk full,
// directory read-only or removed) removes its temporary, so the space it took is given back for
// the run's last words (run.json), and throws WriteError naming the file and the cause.
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace drumdem {

struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void write_file_atomically(const std::filesystem::path& target, std::string_view contents);

// The last resort when a directory no longer takes new files (read-only, say): rewrites an
// existing file in place. Not atomic; used only for run.json after write_file_atomically failed.
// Returns false when that fails too.
bool overwrite_in_place(const std::filesystem::path& target, std::string_view contents) noexcept;

}  // namespace drumdem

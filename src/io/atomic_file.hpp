#pragma once
// Whole-file writes that a crash cannot leave half done: the content goes to a temporary
// file beside the target (a fresh name, created exclusively: a symlink there is never
// followed), is flushed to disk, then renamed over the target.
#include <string>

namespace chuteflow::io {

// Throws std::runtime_error naming the path on failure; the target is then untouched.
void write_file_atomically(const std::string& path, const std::string& content);

// An empty file at a fresh temporary name beside `path` (created exclusively), for writers
// that open their file by name (HDF5) before it is renamed over `path`.
std::string fresh_temporary_file(const std::string& path);

} // namespace chuteflow::io

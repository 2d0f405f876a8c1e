#pragma once
// Whole-file writes that a crash cannot leave half done: the content goes to a temporary
// file beside the target, is flushed to disk, then renamed over the target.
#include <string>

namespace chuteflow::io {

// Throws std::runtime_error naming the path on failure; the target is then untouched.
void write_file_atomically(const std::string& path, const std::string& content);

} // namespace chuteflow::io

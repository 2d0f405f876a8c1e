#pragma once
// A file's whole content in one string: configurations, sweep files, stop records, frames,
// checkpoints and init files are read this way, each caller saying what a failure means.
#include <optional>
#include <string>

namespace chuteflow::io {

// The bytes of the file at `path` (no newline translation); nullopt when it cannot be opened
// or a read fails part way.
std::optional<std::string> read_whole_file(const std::string& path);

// The same, for a file that must be there: std::runtime_error "<path>: cannot be read" if not.
std::string read_required_file(const std::string& path);

} // namespace chuteflow::io

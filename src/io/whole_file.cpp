#include "io/whole_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace chuteflow::io {

std::optional<std::string> read_whole_file(const std::string& path) {
    std::error_code ec; // a directory opens, then reads nothing
    if (std::filesystem::is_directory(path, ec)) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream content;
    // An empty file inserts nothing and marks `content` failed: only the input's state counts.
    content << in.rdbuf();
    if (in.bad()) return std::nullopt;
    return std::move(content).str();
}

} // namespace chuteflow::io

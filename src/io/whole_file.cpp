#include "io/whole_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

std::string read_required_file(const std::string& path) {
    auto content = read_whole_file(path);
    if (!content) throw std::runtime_error(path + ": cannot be read");
    return *std::move(content);
}

} // namespace chuteflow::io

#pragma once
// A string as one single-quoted word for /bin/sh (scripts we write, commands we run).
#include <string>

namespace chuteflow::io {

inline std::string shell_quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

} // namespace chuteflow::io

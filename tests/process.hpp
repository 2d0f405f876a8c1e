#pragma once
// Running the chuteflow command (or any shell command) from a test, and reading files back.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace chuteflow::testing {

struct Result {
    int status;         // the exit status
    std::string output; // stdout and stderr together
};

inline Result shell(const std::string& cmd) {
    FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    std::array<char, 4096> buf{};
    while (fgets(buf.data(), buf.size(), pipe)) out += buf.data();
    const int status = pclose(pipe);
    return {WEXITSTATUS(status), out};
}

// The output, the exit status into *status.
inline std::string shell(const std::string& cmd, int* status) {
    const Result r = shell(cmd);
    *status = r.status;
    return r.output;
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

inline int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

} // namespace chuteflow::testing

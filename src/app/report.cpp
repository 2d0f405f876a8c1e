#include "app/report.hpp"

#include "io/shell_quote.hpp"

#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {

// Debian's python3 (where python3-matplotlib lives) before whatever is first on PATH.
std::string python() {
    if (const char* p = std::getenv("CHUTEFLOW_PYTHON")) return p;
    return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

std::string script() {
    if (const char* d = std::getenv("CHUTEFLOW_PYTHON_DIR"))
        return (fs::path(d) / "chuteflow_report.py").string();
    // An installed binary: P/bin/chuteflow finds P/share/chuteflow/python.
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path installed =
            exe.parent_path() / CHUTEFLOW_INSTALLED_PYTHON_DIR / "chuteflow_report.py";
        if (fs::exists(installed)) return installed.lexically_normal().string();
    }
    return (fs::path(CHUTEFLOW_PYTHON_DIR) / "chuteflow_report.py").string();
}

int capture(const std::string& cmd, std::string& out) {
    FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
    if (!pipe) return -1;
    std::array<char, 4096> buf{};
    while (fgets(buf.data(), buf.size(), pipe)) out += buf.data();
    const int status = pclose(pipe);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

std::vector<std::string> make_report(const std::string& dir) {
    if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": no such directory");
    std::string out;
    if (capture(io::shell_quoted(python()) + " -c 'import matplotlib, numpy'", out) != 0)
        throw std::runtime_error(fmt::format(
            "report needs Python 3 with matplotlib and numpy ({}: install python3-matplotlib "
            "python3-numpy, or set CHUTEFLOW_PYTHON)",
            python()));
    if (!fs::exists(script()))
        throw std::runtime_error(script() + " is missing (set CHUTEFLOW_PYTHON_DIR)");
    out.clear();
    const int rc = capture(io::shell_quoted(python()) + " " + io::shell_quoted(script()) + " " +
                               io::shell_quoted(dir),
                           out);
    std::vector<std::string> lines;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) lines.push_back(line);
    if (rc != 0) {
        const std::string prefix = "chuteflow report: error: ";
        std::string why = lines.empty() ? "the plotting script failed" : lines.back();
        if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
        throw std::runtime_error(why);
    }
    return lines;
}

} // namespace chuteflow::app

#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace chuteflow::io {

namespace {
// A fresh name, created exclusively (mkstemp: O_CREAT | O_EXCL), so that nothing already at a
// temporary name -- a symlink to another file -- is ever opened or written through.
int create_temporary(const std::string& path, std::string& tmp) {
    const std::string pattern = path + ".tmp.XXXXXX";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw std::runtime_error(path + ": cannot be written: " + std::strerror(errno));
    tmp = name.data();
    return fd;
}
} // namespace

std::string fresh_temporary_file(const std::string& path) {
    std::string tmp;
    const int fd = create_temporary(path, tmp);
    const bool ok = ::fchmod(fd, 0644) == 0; // mkstemp's 0600: the writer keeps the mode
    ::close(fd);
    if (!ok) {
        ::unlink(tmp.c_str());
        throw std::runtime_error(path + ": cannot be written: " + std::strerror(errno));
    }
    return tmp;
}

void write_file_atomically(const std::string& path, const std::string& content) {
    std::string tmp;
    const int fd = create_temporary(path, tmp);
    const auto fail = [&](const std::string& why) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw std::runtime_error(path + ": cannot be written: " + why);
    };
    if (::fchmod(fd, 0644) != 0) fail(std::strerror(errno)); // mkstemp's 0600
    std::size_t done = 0;
    while (done < content.size()) {
        const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
        if (w < 0) {
            if (errno == EINTR) continue;
            fail(std::strerror(errno));
        }
        done += static_cast<std::size_t>(w);
    }
    const bool synced = ::fsync(fd) == 0;
    const bool closed = ::close(fd) == 0;
    if (!synced || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        ::unlink(tmp.c_str());
        throw std::runtime_error(path + ": cannot be written: " + why);
    }
}

} // namespace chuteflow::io

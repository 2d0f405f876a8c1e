#include "app/run_lock.hpp"

#include "io/config.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace chuteflow::app {

RunLock::RunLock(const std::string& dir) {
    std::filesystem::create_directories(dir);
    const std::string path = (std::filesystem::path(dir) / kLockFile).string();
    // O_NOFOLLOW: a symlink planted at the lock's name is refused, not followed; O_CLOEXEC: a
    // sweep's workers, started by exec, do not inherit it.
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0)
        throw std::runtime_error(
            fmt::format("{}: cannot be opened: {}", path, std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int e = errno;
        ::close(fd_);
        if (e == EWOULDBLOCK)
            throw io::ConfigError(fmt::format(
                "--out {}: another chuteflow run is writing it (it holds {}); wait for it to "
                "end, or choose another directory",
                dir, path));
        throw std::runtime_error(fmt::format("{}: cannot be locked: {}", path, std::strerror(e)));
    }
}

RunLock::~RunLock() {
    if (fd_ >= 0) ::close(fd_); // releases the lock
}

} // namespace chuteflow::app

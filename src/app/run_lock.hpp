#pragma once
// One run at a time per run directory: an exclusive lock (flock) on DIR/run.lock, held for
// the run's life and released by the kernel on any exit, a crash or a kill included, so that
// a stale lock never blocks a resume. A second run into the directory is refused before it
// touches anything.
#include <string>

namespace chuteflow::app {

inline constexpr const char* kLockFile = "run.lock";

class RunLock {
public:
    // Creates `dir` if need be. Throws io::ConfigError (exit 2) when another process holds
    // the lock, std::runtime_error when the lock file cannot be opened.
    explicit RunLock(const std::string& dir);
    ~RunLock();
    RunLock(const RunLock&) = delete;
    RunLock& operator=(const RunLock&) = delete;

private:
    int fd_ = -1;
};

} // namespace chuteflow::app

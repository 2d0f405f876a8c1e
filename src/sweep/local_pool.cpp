#include "sweep/local_pool.hpp"

#include "app/run_directory.hpp"
#include "sweep/sweep_progress.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace chuteflow::sweep {

namespace {

pid_t spawn_point(const PoolOptions& o, const SweepPlan& plan, std::size_t index) {
    const std::string dir = plan.point_dir(o.out_dir, plan.points[index]);
    std::filesystem::create_directories(dir);
    const std::string log = (std::filesystem::path(dir) / kPointLog).string();
    std::vector<std::string> args = {o.executable, "sweep",   o.sweep_file,         "--out",
                                     o.out_dir,    "--point", std::to_string(index)};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    // Each worker in its own process group: a Ctrl-C on the terminal reaches the sweep only,
    // which then stops every worker once (a second signal would kill one at once, without
    // its checkpoint).
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    pid_t pid = 0;
    const int rc =
        posix_spawn(&pid, o.executable.c_str(), &actions, &attributes, argv.data(), environ);
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0)
        throw std::runtime_error(fmt::format("cannot start {}: {}", o.executable, strerror(rc)));
    return pid;
}

// The last line of the point's log that names an error.
std::string last_error(const std::string& dir) {
    std::ifstream in(std::filesystem::path(dir) / kPointLog);
    std::string line, error = "no error message in run.log";
    while (std::getline(in, line))
        if (line.find("error") != std::string::npos) error = line;
    return error;
}

} // namespace

PoolResult run_local_pool(const SweepPlan& plan, const std::vector<std::size_t>& indices,
                          const PoolOptions& o) {
    PoolResult result;
    std::vector<double> work;
    for (std::size_t i : indices) work.push_back(point_work(plan.points[i]));
    SweepProgress progress(o.log, o.log_is_terminal, indices.size(), work);
    std::map<pid_t, std::size_t> running; // pid -> position in `indices`
    // A chained point waits for its predecessor: for one of this pool's points to finish,
    // or (already finished before) not at all.
    enum class Wait { ready, predecessor, started, dropped };
    std::vector<Wait> wait(indices.size(), Wait::ready);
    std::map<std::size_t, std::size_t> position; // plan index -> position in `indices`
    for (std::size_t k = 0; k < indices.size(); ++k) position[indices[k]] = k;
    const auto drop = [&](std::size_t k, const std::string& why) {
        wait[k] = Wait::dropped;
        ++result.failed;
        result.failures.push_back(plan.points[indices[k]].name + ": " + why);
        progress.done(k, plan.points[indices[k]].name, "FAILED: " + why, running.size(), false);
    };
    for (std::size_t k = 0; k < indices.size(); ++k) {
        const auto& before = plan.points[indices[k]].predecessor;
        if (!before) continue;
        if (position.count(*before))
            wait[k] = Wait::predecessor;
        else if (!point_finished(plan, plan.points[*before], o.out_dir))
            drop(k, "its predecessor " + plan.points[*before].name + " has not finished");
    }
    // The points whose predecessor was position k: ready, or dropped when it failed.
    const auto release = [&](std::size_t k, bool finished) {
        for (std::size_t j = 0; j < indices.size(); ++j) {
            const auto& before = plan.points[indices[j]].predecessor;
            if (wait[j] != Wait::predecessor || !before || *before != indices[k]) continue;
            if (finished)
                wait[j] = Wait::ready;
            else
                drop(j, "its predecessor " + plan.points[indices[k]].name + " did not finish");
        }
    };
    const auto next_ready = [&] {
        return static_cast<std::size_t>(std::find(wait.begin(), wait.end(), Wait::ready) -
                                        wait.begin());
    };
    bool stopping = false;
    // Once stopping, the points not started stay for the resumed sweep: only the running
    // ones are waited for.
    while ((!stopping && next_ready() < indices.size()) || !running.empty()) {
        if (!stopping && o.stop_requested && o.stop_requested->load()) {
            stopping = result.stopped = true;
            for (const auto& [pid, k] : running) kill(pid, SIGTERM);
        }
        for (std::size_t next = next_ready();
             !stopping && next < indices.size() && static_cast<int>(running.size()) < o.jobs;
             next = next_ready()) {
            running[spawn_point(o, plan, indices[next])] = next;
            wait[next] = Wait::started;
        }
        int status = 0;
        const pid_t pid = waitpid(-1, &status, WNOHANG);
        if (pid <= 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            progress.tick(running.size());
            continue;
        }
        const auto it = running.find(pid);
        if (it == running.end()) continue;
        const std::size_t k = it->second;
        running.erase(it);
        const SweepPoint& point = plan.points[indices[k]];
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (code == 0) {
            ++result.finished;
            progress.done(k, point.name, "done", running.size(), true);
            release(k, true);
        } else if (code > 128 && stopping) {
            ++result.interrupted;
            progress.done(k, point.name, "interrupted (checkpoint written)", running.size(), false);
        } else {
            ++result.failed;
            const std::string why = last_error(plan.point_dir(o.out_dir, point));
            result.failures.push_back(point.name + ": " + why);
            progress.done(k, point.name, "FAILED: " + why, running.size(), false);
            release(k, false);
        }
    }
    progress.finish();
    return result;
}

} // namespace chuteflow::sweep

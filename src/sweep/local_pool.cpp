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
#include <utility>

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

PoolResult run_local_pool(const SweepPlan& first_plan, const std::vector<std::size_t>& indices,
                          const PoolOptions& o, const GrowPool& grow) {
    PoolResult result;
    SweepPlan plan = first_plan;
    // A chained point waits for its predecessor: for one of this pool's points to finish,
    // or (already finished before) not at all.
    enum class Wait { ready, predecessor, started, finished, dropped };
    struct Entry {
        std::size_t index; // in `plan`
        Wait wait = Wait::ready;
    };
    std::vector<Entry> entries; // k: the point's position in the pool and in `progress`
    std::vector<double> work;
    for (std::size_t i : indices) {
        entries.push_back({i});
        work.push_back(point_work(plan.points[i]));
    }
    SweepProgress progress(o.log, o.log_is_terminal, indices.size(), work);
    std::map<pid_t, std::size_t> running; // pid -> k
    const auto name = [&](std::size_t k) -> const std::string& {
        return plan.points[entries[k].index].name;
    };
    const auto entry_of = [&](std::size_t index) -> std::optional<std::size_t> {
        for (std::size_t k = 0; k < entries.size(); ++k)
            if (entries[k].index == index) return k;
        return std::nullopt;
    };
    // Entry k failed or cannot run: reported, and so is every entry waiting on it (wherever
    // it lies in the pool: one settled before k waits on it already).
    const auto drop = [&](std::size_t k, const std::string& why) {
        std::vector<std::pair<std::size_t, std::string>> todo{{k, why}};
        while (!todo.empty()) {
            const auto [d, reason] = todo.back();
            todo.pop_back();
            entries[d].wait = Wait::dropped;
            ++result.failed;
            result.failures.push_back(name(d) + ": " + reason);
            progress.done(d, name(d), "FAILED: " + reason, running.size(), false);
            for (std::size_t j = 0; j < entries.size(); ++j) {
                const auto& before = plan.points[entries[j].index].predecessor;
                if (entries[j].wait == Wait::predecessor && before && *before == entries[d].index)
                    todo.emplace_back(j, "its predecessor " + name(d) + " did not finish");
            }
        }
    };
    // Entries from `first` on: each waits for its predecessor while that is one of the pool's
    // points still to finish, and is dropped when that failed or is nowhere to be found.
    const auto settle = [&](std::size_t first) {
        for (std::size_t k = first; k < entries.size(); ++k) {
            const auto& before = plan.points[entries[k].index].predecessor;
            if (!before) continue;
            const std::optional<std::size_t> e = entry_of(*before);
            const std::string& what = plan.points[*before].name;
            if (e && entries[*e].wait == Wait::dropped)
                drop(k, "its predecessor " + what + " did not finish");
            else if (e && entries[*e].wait != Wait::finished)
                entries[k].wait = Wait::predecessor;
            else if (!e && !point_finished(plan, plan.points[*before], o.out_dir))
                drop(k, "its predecessor " + what + " has not finished");
        }
    };
    settle(0);
    // The points whose predecessor was entry k, which finished: ready.
    const auto release = [&](std::size_t k) {
        for (std::size_t j = 0; j < entries.size(); ++j) {
            const auto& before = plan.points[entries[j].index].predecessor;
            if (entries[j].wait == Wait::predecessor && before && *before == entries[k].index)
                entries[j].wait = Wait::ready;
        }
    };
    // The plan grown: the entries' indices moved to the new plan's, its new points appended.
    const auto take = [&](PoolGrowth g) {
        std::map<std::string, std::size_t> index;
        for (std::size_t i = 0; i < g.plan.points.size(); ++i) index[g.plan.points[i].name] = i;
        for (Entry& e : entries) e.index = index.at(plan.points[e.index].name);
        plan = std::move(g.plan);
        const std::size_t first = entries.size();
        for (std::size_t i : g.indices)
            if (!entry_of(i)) {
                entries.push_back({i});
                progress.add(point_work(plan.points[i]));
            }
        settle(first);
    };
    const auto next_ready = [&] {
        for (std::size_t k = 0; k < entries.size(); ++k)
            if (entries[k].wait == Wait::ready) return k;
        return entries.size();
    };
    bool stopping = false;
    // Once stopping, the points not started stay for the resumed sweep: only the running
    // ones are waited for.
    while ((!stopping && next_ready() < entries.size()) || !running.empty()) {
        if (!stopping && o.stop_requested && o.stop_requested->load()) {
            stopping = result.stopped = true;
            for (const auto& [pid, k] : running) kill(pid, SIGTERM);
        }
        for (std::size_t next = next_ready();
             !stopping && next < entries.size() && static_cast<int>(running.size()) < o.jobs;
             next = next_ready()) {
            running[spawn_point(o, plan, entries[next].index)] = next;
            entries[next].wait = Wait::started;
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
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (code == 0) {
            ++result.finished;
            entries[k].wait = Wait::finished;
            progress.done(k, name(k), "done", running.size(), true);
            release(k);
            if (grow && !stopping)
                if (std::optional<PoolGrowth> g = grow(plan)) take(std::move(*g));
        } else if (code > 128 && stopping) {
            ++result.interrupted;
            progress.done(k, name(k), "interrupted (checkpoint written)", running.size(), false);
        } else {
            drop(k, last_error(plan.point_dir(o.out_dir, plan.points[entries[k].index])));
        }
    }
    progress.finish();
    return result;
}

} // namespace chuteflow::sweep

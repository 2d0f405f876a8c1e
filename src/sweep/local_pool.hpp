#pragma once
// The points of a sweep run by `jobs` worker processes on this machine: each point is a
// child `chuteflow sweep SWEEP --out DIR --point I` (its own process, so its threads, its
// memory and a crash stay its own), started as soon as a worker is free.
#include "sweep/sweep_plan.hpp"

#include <atomic>
#include <ostream>
#include <string>
#include <vector>

namespace chuteflow::sweep {

struct PoolOptions {
    std::string executable; // this program
    std::string sweep_file; // the resolved sweep.toml the children read
    std::string out_dir;
    int jobs = 1;
    std::ostream* log = nullptr;
    bool log_is_terminal = false;
    const std::atomic<bool>* stop_requested = nullptr; // SIGTERM to the workers, then return
};

struct PoolResult {
    std::size_t finished = 0, skipped = 0, failed = 0, interrupted = 0;
    std::vector<std::string> failures; // "name: last error line"
    bool stopped = false;
};

// Runs the points whose indices are given.
PoolResult run_local_pool(const SweepPlan& plan, const std::vector<std::size_t>& indices,
                          const PoolOptions& options);

} // namespace chuteflow::sweep

#pragma once
// The points of a sweep run by `jobs` worker processes on this machine: each point is a
// child `chuteflow sweep SWEEP --out DIR --point I` (its own process, so its threads, its
// memory and a crash stay its own), started as soon as a worker is free.
#include "sweep/sweep_plan.hpp"

#include <atomic>
#include <functional>
#include <optional>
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

// What a pool may be given while it runs: a plan holding every point of the one before
// (found by name: their indices may move) and more, and the indices in it of the points to
// run (those the pool already has are skipped).
struct PoolGrowth {
    SweepPlan plan;
    std::vector<std::size_t> indices;
};
// Asked after each point that finishes (a refinement round on what has finished so far, so
// that a holdup's refinement starts while another holdup's chain still runs); nothing: no
// more points.
using GrowPool = std::function<std::optional<PoolGrowth>(const SweepPlan& current)>;

// Runs the points whose indices are given, and those `grow` adds.
PoolResult run_local_pool(const SweepPlan& plan, const std::vector<std::size_t>& indices,
                          const PoolOptions& options, const GrowPool& grow = {});

} // namespace chuteflow::sweep

#pragma once
// `chuteflow sweep`: a grid over (theta, H) run by local worker processes, by the ranks of
// an MPI job, one point per SLURM array task (--point), or turned into SLURM scripts
// (--emit-slurm); phase_diagram.csv and scaling.json at the end.
#include <atomic>
#include <optional>
#include <ostream>
#include <string>

namespace chuteflow::sweep {

struct SweepOptions {
    std::string sweep_file;
    std::string out_dir;              // default: runs/<sweep file name>
    int jobs = 0;                     // 0: cores / threads_per_point
    std::optional<std::size_t> point; // run this point only (no tables)
    bool emit_slurm = false;
    std::string executable; // this program, for the worker processes
    std::ostream* log = nullptr;
    bool log_is_terminal = false;
    const std::atomic<bool>* stop_requested = nullptr;
};

struct SweepResult {
    bool interrupted = false;
    std::size_t failed = 0;
};

// Throws io::ConfigError on a bad sweep file or base configuration (nothing run).
SweepResult run_sweep(SweepOptions options);

// Whether dir is a sweep's output folder (it holds sweep.toml).
bool is_sweep_directory(const std::string& dir);

// `chuteflow analyze DIR` on a sweep: rewrites each point's summary.json, then
// phase_diagram.csv and scaling.json; returns
// the number of points with results.
std::size_t analyze_sweep_directory(const std::string& dir, std::ostream* log);

} // namespace chuteflow::sweep

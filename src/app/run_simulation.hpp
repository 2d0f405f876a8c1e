#pragma once
// One run: from a prepared configuration to a finished run directory.
#include "app/prepared_run.hpp"

#include <atomic>
#include <ostream>
#include <stdexcept>
#include <string>

namespace chuteflow::app {

struct RunOptions {
    std::string out_dir;
    bool fresh = false;          // replace a run already in out_dir
    std::ostream* log = nullptr; // progress and notices (stderr in the CLI); null: silent
    bool log_is_terminal = false;
    // Polled between samples: when set, the run writes a checkpoint and returns.
    const std::atomic<bool>* stop_requested = nullptr;
};

// A run that had begun writing its directory and could not go on (a failed write: no space,
// no permission, a vanished directory): its files and last good checkpoint are kept.
class RunStopped : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct RunResult {
    std::uint64_t steps = 0; // taken in this call
    double elapsed_s = 0;
    double grain_steps_per_s = 0;
    bool interrupted = false; // stopped on request, checkpoint written
    double t_end = 0;
};

// Writes the run directory (DESIGN.md): config.toml, timeseries.csv, fields.csv,
// profile.csv, summary.json, performance.json and checkpoints. A directory that holds a run
// with the same configuration (run.duration, run.threads and output.checkpoint_interval
// aside) is continued from its latest valid checkpoint; one with another configuration is
// refused (io::ConfigError) unless `fresh`. Throws core::SimulationFault if the run had to
// stop (the files and the last checkpoint are kept), RunStopped if a write failed once the
// run had begun writing, io::CheckpointError if the directory's checkpoints are all corrupt.
RunResult run_simulation(const PreparedRun& run, const RunOptions& options);

} // namespace chuteflow::app

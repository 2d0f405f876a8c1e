#pragma once
// One run: from a prepared configuration to a finished run directory.
#include "app/prepared_run.hpp"

#include <ostream>
#include <string>

namespace chuteflow::app {

struct RunOptions {
    std::string out_dir;
    bool fresh = false;           // replace a run already in out_dir
    std::ostream* log = nullptr;  // progress and notices (stderr in the CLI); null: silent
    bool log_is_terminal = false;
};

struct RunResult {
    std::uint64_t steps = 0;
    double elapsed_s = 0;
    double grain_steps_per_s = 0;
};

// Writes config.toml, timeseries.csv and summary.json into out_dir. Throws io::ConfigError
// if out_dir already holds a run (and !fresh), core::SimulationFault if the run had to stop
// (the files written so far are kept).
RunResult run_simulation(const PreparedRun& run, const RunOptions& options);

} // namespace chuteflow::app

#pragma once
// Opening a run directory: a fresh start (its run files removed) or the checkpoint to continue
// from, each checked before anything is written.
#include "app/prepared_run.hpp"
#include "app/run_simulation.hpp"
#include "io/checkpoint_file.hpp"

#include <optional>
#include <string>

namespace chuteflow::app {

// The checkpoint to continue from (none: a fresh start, the directory emptied of run files).
// A resume is refused (io::ConfigError, io::CheckpointError) when the directory holds another
// configuration, when the checkpoint's own physics differs (its grain count, its whole
// configuration from version 8), when its time series' columns are not this build's, when
// run.duration is shorter than what was simulated, or when timeseries.csv is shorter than at
// the checkpoint. `notice` gets what the user should know (a corrupt checkpoint skipped).
std::optional<io::RunCheckpoint> open_run_directory(const PreparedRun& run, const RunOptions& o,
                                                    std::string& notice);

} // namespace chuteflow::app

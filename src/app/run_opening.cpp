#include "app/run_opening.hpp"

#include "app/run_directory.hpp"
#include "app/snapshot_series.hpp"
#include "io/config.hpp"
#include "io/frame_file.hpp"
#include "io/stop_record.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <vector>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {

// A resume is checked against the checkpoint's own physics, whatever config.toml says (it
// may have been edited): its grain count, and from version 8 its whole configuration, with
// what a continuation may change (continuation_difference) aside.
void check_checkpoint_physics(const io::RunCheckpoint& c, const PreparedRun& run,
                              const std::string& dir) {
    if (c.engine.particles.size() != run.particles.size())
        throw io::ConfigError(fmt::format(
            "--out {}: its checkpoint holds {} grains, the configuration {}; choose another "
            "directory or pass --fresh",
            dir, c.engine.particles.size(), run.particles.size()));
    if (c.config_text.empty()) return;
    const io::Config made = io::parse_config(c.config_text, dir + "/" + io::kCheckpointFile, dir);
    const std::string diff = continuation_difference(made, run.config);
    if (!diff.empty())
        throw io::ConfigError(fmt::format("--out {}: its checkpoint was made with another "
                                          "configuration ({} differs); choose another directory "
                                          "or pass --fresh",
                                          dir, diff));
}

// A resumed run appends to its time series: refused (before anything is written) when the
// file's columns are not this build's (a run begun by an older build, before core_y).
void check_timeseries_columns(const std::string& dir) {
    std::ifstream in(fs::path(dir) / kTimeseriesFile);
    std::string header;
    std::getline(in, header);
    std::string expected;
    for (const std::string& c : kTimeseriesColumns) {
        if (!expected.empty()) expected += ',';
        expected += c;
    }
    if (header != expected)
        throw io::ConfigError(fmt::format(
            "--out {}: its {} has other columns than this build writes ({}); finish it with the "
            "build that began it, or pass --fresh",
            dir, kTimeseriesFile, header));
}

// Run.duration shorter than what was simulated, or a time series cut below the checkpoint's.
void check_resumable(const io::RunCheckpoint& c, const PreparedRun& run, const std::string& dir) {
    if (c.engine.step > run.total_steps)
        throw io::ConfigError(fmt::format("run.duration: {} is shorter than the {} already "
                                          "simulated in {}",
                                          run.config.run.duration,
                                          static_cast<double>(c.engine.step) * run.params.dt, dir));
    const fs::path series = fs::path(dir) / kTimeseriesFile;
    if (!fs::exists(series) || fs::file_size(series) < c.timeseries_bytes)
        throw io::CheckpointError(dir + "/" + kTimeseriesFile +
                                  " is shorter than at the checkpoint");
}

} // namespace

std::optional<io::RunCheckpoint> open_run_directory(const PreparedRun& run, const RunOptions& o,
                                                    std::string& notice) {
    const fs::path dir(o.out_dir);
    const std::vector<const char*> files = {kConfigFile,
                                            kTimeseriesFile,
                                            kFieldsFile,
                                            kFieldsHdf5File,
                                            kProfileFile,
                                            kFinalMapFile,
                                            kSummaryFile,
                                            kPerformanceFile,
                                            io::kCheckpointFile,
                                            io::kPreviousCheckpointFile,
                                            io::kNewCheckpointFile,
                                            io::kStopRecordFile,
                                            io::kFramesFile,
                                            kWallProfileFile,
                                            kBaseProfileFile};
    if (fs::exists(dir / kConfigFile) && !o.fresh) {
        const std::string diff =
            continuation_difference(io::load_config((dir / kConfigFile).string()), run.config);
        if (!diff.empty())
            throw io::ConfigError(
                fmt::format("--out {}: holds a run with another configuration ({} "
                            "differs); choose another directory or pass --fresh",
                            o.out_dir, diff));
        std::optional<io::RunCheckpoint> c = io::load_latest_checkpoint(o.out_dir, notice);
        if (c) {
            check_checkpoint_physics(*c, run, o.out_dir);
            check_timeseries_columns(o.out_dir);
            check_resumable(*c, run, o.out_dir);
            return c;
        }
        notice += "no checkpoint yet: starting again from t = 0\n";
    }
    fs::create_directories(dir);
    for (const char* f : files) fs::remove(dir / f);
    fs::remove_all(dir / kSnapshotDir);
    return std::nullopt;
}

} // namespace chuteflow::app

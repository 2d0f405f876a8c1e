#pragma once
// A run once its directory is open: the engine and what it feeds (time series, fields, the
// stop rules, snapshots, frames, progress), advanced sample by sample, checkpointed, and
// finished with the summary and performance.json. run_simulation() opens the directory and
// drives it.
#include "app/frame_series.hpp"
#include "app/known_stop.hpp"
#include "app/prepared_run.hpp"
#include "app/progress.hpp"
#include "app/run_simulation.hpp"
#include "app/snapshot_series.hpp"
#include "app/timeseries_sink.hpp"
#include "core/engine.hpp"
#include "io/checkpoint_file.hpp"
#include "measure/field_accumulator.hpp"
#include "measure/field_observer.hpp"
#include "measure/timeseries_observer.hpp"

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace chuteflow::app {

class RunLoop {
public:
    // From a fresh start (`resume` empty) or a checkpoint; writes config.toml and starts the
    // time series. `writing` is set once the directory's files begin to change.
    RunLoop(const PreparedRun& run, const RunOptions& options,
            std::optional<io::RunCheckpoint> resume, const std::string& notice, bool& writing);
    RunLoop(const RunLoop&) = delete;
    RunLoop& operator=(const RunLoop&) = delete;

    // Advances to the end, or to a stop request (answered by a checkpoint); then, unless
    // interrupted, the final checkpoint, summary.json and performance.json.
    RunResult run();

private:
    void restore_window(io::RunCheckpoint& resume);
    // Between samples: the stop rules, snapshots, frames, checkpoints and field flushes.
    void after_sample(std::uint64_t step);
    void checkpoint();
    void finish();
    std::vector<io::RunSegment> segments_so_far() const;
    analysis::FieldMaps sample_maps() const; // the x-averaged maps of the grains now
    std::uint64_t steps_of(double t) const;

    const PreparedRun& run_;
    const RunOptions& options_;
    const std::string dir_;
    core::Engine engine_;
    std::optional<SnapshotSeries> snapshots_;
    TimeseriesSink sink_;
    measure::TimeseriesObserver timeseries_;
    measure::FieldAccumulator fields_;
    measure::FieldObserver field_observer_;
    std::uint64_t end_step_;
    bool steady_seen_ = false;
    std::optional<KnownStop> known_; // run.stop_when_known: where the window starts and ends
    std::ostream null_stream_{nullptr};
    ProgressReporter progress_;
    std::vector<core::Observer*> observers_;
    // The segments before this one (the checkpoint's); this one from start_step_.
    std::vector<io::RunSegment> earlier_;
    std::uint64_t start_step_;
    double cpu_at_start_;
    std::optional<FrameSeries> frames_;
    std::uint64_t checkpoint_every_, flush_every_, last_checkpoint_, last_flush_;
    RunResult result_;
};

} // namespace chuteflow::app

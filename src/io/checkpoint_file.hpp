#pragma once
// Checkpoints of a run: everything needed to continue it exactly where it stopped.
//
// Format (version 8): the 8 bytes "CHUTECKP", a uint32 version, the payload (engine state,
// accumulated fields, the run loop's state, the length of timeseries.csv at the
// checkpoint, the time series' sums of the interval in progress, the run's segments so far),
// and a 64-bit FNV-1a checksum of all that precedes it. Values are in the machine's native layout.
// Writing is atomic and keeps the previous checkpoint: the new one is written and synced under a
// temporary name, then the current one becomes checkpoint.prev.bin and the new one checkpoint.bin.
//
// Version 12 gives the contact histories' layout (their number of components: 6 with
// rolling resistance); older ones read with the 3 of the shear displacement.
// Version 8 added the resolved configuration the run was made with (its TOML), so that a
// resume is checked against the checkpoint's own physics; older ones read without it.
// Version 7 added run.stop_when_known's state (analysis::StopState and the window's halves);
// older ones read without it.
// Versions up to 5 do not give the segments: they read with one unmeasured segment from step 0
// to the checkpoint's step.
// Versions up to 4 do not give the list's skin: they read with it 0 (unknown), and the
// engine rebuilds the list before its first step.
// Versions up to 3 had no bumpy base: they read with its wall slots empty. Version 2
// checkpoints were taken at samples only: they read with empty interval sums.
// Version 1 (builds before the temperature blocks) held field sums of another kind: such a
// checkpoint is read with its field sums marked unusable, so that a run extended past it
// (whose averaging window moves, its sums starting over) continues, and one that would need
// them is refused.
#include "analysis/stop_rule.hpp"
#include "core/engine.hpp"
#include "measure/field_accumulator.hpp"
#include "measure/timeseries_observer.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace chuteflow::io {

inline constexpr const char* kCheckpointFile = "checkpoint.bin";
inline constexpr const char* kPreviousCheckpointFile = "checkpoint.prev.bin";
inline constexpr const char* kNewCheckpointFile = "checkpoint.new.bin";
inline constexpr std::uint32_t kCheckpointVersion = 13;

// A stretch of a run made by one process: steps [from_step, to_step) on `threads` threads in
// `elapsed_s` of wall time. A run resumed n times has n + 1 of them, so that its cost is what
// its segments took (the work redone after a kill since the last checkpoint is counted once).
struct RunSegment {
    std::uint64_t from_step = 0, to_step = 0;
    std::uint32_t threads = 0;
    double elapsed_s = -1; // < 0: not measured (taken by a build before checkpoint version 6)
    // The process's CPU time over the segment (user + system, all threads; < 0: not measured,
    // before version 10). What the segment cost, whatever else shared the machine: wall time
    // times threads overstates it when other work competes for the cores.
    double cpu_s = -1;
    bool measured() const { return elapsed_s >= 0; }
    bool operator==(const RunSegment&) const = default;
};

// run.stop_when_known's state (app/known_stop.hpp): the rule's, and the window's halves' sums.
struct KnownStopState {
    analysis::StopState state;
    measure::FieldAccumulator::State first_half, second_half;
};

struct RunCheckpoint {
    core::EngineState engine;
    measure::FieldAccumulator::State fields;
    bool fields_usable = true; // false: an older build's sums of some samples (before 9)
    double field_start = 0, field_stop = 0;
    bool steady_seen = false;
    std::uint64_t end_step = 0;
    std::uint64_t timeseries_bytes = 0; // timeseries.csv's length at the checkpoint
    // Between two samples (a stop request mid-interval): the interval's boundary-force sums.
    measure::TimeseriesObserver::Partial timeseries_partial;
    std::vector<RunSegment> segments;         // from step 0 to the checkpoint's step
    std::optional<KnownStopState> known_stop; // run.stop_when_known's rule and halves
    std::string config_text; // the run's resolved configuration (io::to_toml); "" before v8
};

class CheckpointError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// `version`: an older layout (2 to 5), for the tests of reading what older builds wrote.
std::string encode_checkpoint(const RunCheckpoint& c, std::uint32_t version = kCheckpointVersion);
// Throws CheckpointError naming what is wrong (magic, version, checksum, truncation).
RunCheckpoint decode_checkpoint(const std::string& bytes);

void write_checkpoint(const std::string& dir, const RunCheckpoint& c);

// The newest valid checkpoint in `dir`: corrupt or truncated files are skipped (each
// skipped file adds a line to `skipped`). Empty when there is none at all; throws
// CheckpointError when checkpoint files exist but none is valid.
std::optional<RunCheckpoint> load_latest_checkpoint(const std::string& dir, std::string& skipped);

} // namespace chuteflow::io

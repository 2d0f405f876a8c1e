#pragma once
// The particle snapshots of a run: snapshots/snap_<step>.vtp every output.snapshot_interval
// and snapshots/snapshots.pvd listing them (ParaView opens the whole series from it), both
// written atomically.
#include "core/engine.hpp"
#include "io/vtp_writer.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace chuteflow::app {

inline constexpr const char* kSnapshotDir = "snapshots";
inline constexpr const char* kSnapshotSeriesFile = "snapshots.pvd";

class SnapshotSeries {
public:
    // Takes over the snapshots already in run_dir up to `current_step`; later ones (written
    // after the checkpoint a resumed run starts from) are removed: they will be rewritten.
    SnapshotSeries(const std::string& run_dir, std::uint64_t current_step, double dt);
    void write(const core::Engine& engine);

private:
    void write_collection() const;
    std::string dir_;
    double dt_;
    std::vector<std::uint64_t> steps_;
};

} // namespace chuteflow::app

#pragma once
// From a validated configuration to everything the engine needs: the grains, the engine
// parameters and the step counts. All refusals happen here, before anything is written.
#include "core/engine.hpp"
#include "core/particles.hpp"
#include "io/config.hpp"

#include <cstdint>
#include <string>

namespace chuteflow::app {

struct PreparedRun {
    io::Config config; // resolved: run.dt and run.threads as used, the flow key given
    core::EngineParams params;
    core::Particles particles;
    double mass_holdup = 0;  // of the grains actually placed
    double contact_time = 0; // shortest binary contact
    std::uint64_t total_steps = 0;
    std::uint64_t sample_every = 0;   // steps between timeseries rows
    std::uint64_t snapshot_every = 0; // steps between snapshots (0: none)
    std::uint64_t frame_every = 0;    // steps between frames of the maps (0: none)
    // Samples in a temperature block (output.temperature_window, at least one sample).
    std::size_t temperature_block_samples = 1;
    std::string derived_comment; // the flow quantity that was not given
};

// Bounds on what a run plans, refused by name before anything is allocated or written.
inline constexpr double kMaxSteps = 1e12; // 5e4 times the paper's 2000 at the automatic step
inline constexpr double kMaxRows = 1e8;   // of timeseries.csv (~15 GB)

// Throws io::ConfigError or setup::InitFileError with one line naming the culprit.
PreparedRun prepare_run(const io::Config& config);

} // namespace chuteflow::app

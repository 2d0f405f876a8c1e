#pragma once
// `chuteflow export-state DIR FILE`: the grains of a run's latest checkpoint as an init file
// (init.file), so that a new run starts from a developed flow instead of the lattice.
#include <cstddef>
#include <string>

namespace chuteflow::app {

// Writes FILE atomically and returns the number of grains and the checkpoint's time.
// Throws io::CheckpointError or io::ConfigError naming the directory.
struct ExportedState {
    std::size_t grains = 0;
    double time = 0;
};
ExportedState export_state(const std::string& dir, const std::string& file);

} // namespace chuteflow::app

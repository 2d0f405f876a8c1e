#include "app/export_state.hpp"

#include "app/prepared_run.hpp"
#include "app/run_directory.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "setup/init_file.hpp"

#include <filesystem>

namespace chuteflow::app {

ExportedState export_state(const std::string& dir, const std::string& file) {
    const std::filesystem::path config = std::filesystem::path(dir) / kConfigFile;
    if (!std::filesystem::exists(config))
        throw io::ConfigError(dir + ": no " + std::string(kConfigFile) + " (not a run directory)");
    const io::Config c = io::load_config(config.string());
    std::string skipped;
    const std::optional<io::RunCheckpoint> ck = io::load_latest_checkpoint(dir, skipped);
    if (!ck) throw io::CheckpointError(dir + ": no checkpoint to export");
    const core::Channel channel{c.geometry.length, c.geometry.width, c.geometry.periodic_y};
    io::write_file_atomically(file, setup::init_file_text(ck->engine.particles, channel));
    return {ck->engine.particles.size(), static_cast<double>(ck->engine.step) * c.run.dt};
}

} // namespace chuteflow::app

#include "app/snapshot_series.hpp"

#include "io/atomic_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <regex>

namespace chuteflow::app {

namespace fs = std::filesystem;

namespace {
std::string file_name(std::uint64_t step) {
    return fmt::format("snap_{:012d}.vtp", step);
}
} // namespace

SnapshotSeries::SnapshotSeries(const std::string& run_dir, std::uint64_t current_step, double dt)
    : dir_((fs::path(run_dir) / kSnapshotDir).string()), dt_(dt) {
    fs::create_directories(dir_);
    const std::regex pattern("snap_([0-9]{12})\\.vtp");
    for (const auto& entry : fs::directory_iterator(dir_)) {
        std::smatch m;
        const std::string name = entry.path().filename().string();
        if (!std::regex_match(name, m, pattern)) continue;
        const std::uint64_t step = std::stoull(m[1].str());
        if (step <= current_step)
            steps_.push_back(step);
        else
            fs::remove(entry.path());
    }
    std::sort(steps_.begin(), steps_.end());
    write_collection();
}

void SnapshotSeries::write(const core::Engine& engine) {
    const std::uint64_t step = engine.step();
    io::write_file_atomically((fs::path(dir_) / file_name(step)).string(),
                              io::vtp_snapshot(engine.particles(), engine.contact_counts(),
                                               engine.time(), engine.params().channel,
                                               engine.params().base));
    if (steps_.empty() || steps_.back() < step) steps_.push_back(step);
    write_collection();
}

void SnapshotSeries::write_collection() const {
    std::vector<io::SnapshotEntry> entries;
    for (std::uint64_t s : steps_) entries.push_back({static_cast<double>(s) * dt_, file_name(s)});
    io::write_file_atomically((fs::path(dir_) / kSnapshotSeriesFile).string(),
                              io::pvd_collection(entries));
}

} // namespace chuteflow::app

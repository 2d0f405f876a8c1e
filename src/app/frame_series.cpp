#include "app/frame_series.hpp"

#include "io/atomic_file.hpp"
#include "io/whole_file.hpp"

#include <algorithm>
#include <filesystem>

namespace chuteflow::app {

namespace {
constexpr double kVolumeShown = 0.999;

analysis::FieldMaps trimmed(const analysis::FieldMaps& m) {
    std::vector<double> row(m.nz, 0.0);
    double total = 0;
    for (std::size_t iz = 0; iz < m.nz; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy) row[iz] += m.bins.nu[iz * m.ny + iy];
    for (double r : row) total += r;
    std::size_t nz = m.nz;
    double below = 0;
    for (std::size_t iz = 0; iz < m.nz; ++iz) {
        below += row[iz];
        if (below >= kVolumeShown * total) {
            nz = std::min(m.nz, iz + 2);
            break;
        }
    }
    analysis::FieldMaps out = m;
    out.nz = nz;
    for (auto* v : {&out.bins.nu, &out.bins.vx, &out.bins.vy, &out.bins.vz, &out.bins.T})
        v->resize(nz * m.ny);
    return out;
}
} // namespace

FrameSeries::FrameSeries(const std::string& run_dir, double current_time)
    : path_((std::filesystem::path(run_dir) / io::kFramesFile).string()) {
    if (!std::filesystem::exists(path_)) return;
    frames_ = io::parse_frames(io::read_whole_file(path_).value_or(""), path_);
    std::erase_if(frames_, [&](const io::Frame& f) { return f.t > current_time + 1e-9; });
}

void FrameSeries::add(double t, const analysis::FieldMaps& sample, double window_start) {
    std::erase_if(frames_, [&](const io::Frame& f) { return f.t < window_start - 1e-9; });
    frames_.push_back({t, trimmed(sample)});
}

void FrameSeries::write() const {
    io::write_file_atomically(path_, io::frames_binary(frames_));
}

} // namespace chuteflow::app

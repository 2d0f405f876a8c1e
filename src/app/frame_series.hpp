#pragma once
// The time-resolved maps of a run (output.frame_interval): a frame of the x-averaged maps of
// one sample every interval inside the averaging window, kept in memory and written to
// frames.bin (io/frame_file.hpp) atomically with each checkpoint and at the end, so that a
// resumed run holds the frames up to its checkpoint and writes the rest again.
#include "analysis/fields.hpp"
#include "io/frame_file.hpp"

#include <string>
#include <vector>

namespace chuteflow::app {

class FrameSeries {
public:
    // The frames already in run_dir up to `current_time` (none for a fresh run).
    FrameSeries(const std::string& run_dir, double current_time);
    // The frame of a sample at time t, in a window that starts at `window_start`: frames
    // before the window (which moved to where saturation was seen) are dropped. Each frame
    // keeps the rows up to the height below which 99.9 % of its grains' volume lies (and one
    // more): a gas's few grains high above it would otherwise make every frame tall.
    void add(double t, const analysis::FieldMaps& sample, double window_start);
    void write() const;
    std::size_t size() const { return frames_.size(); }

private:
    std::string path_;
    std::vector<io::Frame> frames_;
};

} // namespace chuteflow::app

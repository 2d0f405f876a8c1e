#pragma once
// frames.bin: x-averaged (y, z) maps of single samples (nu, vx, vy, vz, T), a frame every
// output.frame_interval over the run's averaging window: the time-resolved maps (a core
// swinging, rolls turning) beside fields.csv's window means. A compact binary read by
// python/chuteflow/data.py (load_frames):
//   "CHUTEFRM", uint32 version (1), uint64 frame count, then per frame: float64 t,
//   uint64 ny, uint64 nz, float64 bin_y, float64 bin_z, then float32 nu, vx, vy, vz, T,
//   each nz * ny values, iz-major (y fastest), as fields.csv's rows.
// Native byte order (little-endian on the machines this runs on).
#include "analysis/fields.hpp"

#include <string>
#include <vector>

namespace chuteflow::io {

inline constexpr const char* kFramesFile = "frames.bin";

struct Frame {
    double t = 0;
    analysis::FieldMaps maps; // values as float32 once written
};

std::string frames_binary(const std::vector<Frame>& frames);
// Throws std::runtime_error naming `source` on a malformed file.
std::vector<Frame> parse_frames(const std::string& bytes, const std::string& source);

} // namespace chuteflow::io

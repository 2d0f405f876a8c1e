#pragma once
// Initial state from a CSV file: header `x,y,z,vx,vy,vz[,wx,wy,wz][,d]` (any column order),
// one grain per row. Missing angular velocities are zero, a missing diameter is `diameter`.
#include "core/channel.hpp"
#include "core/particles.hpp"

#include <stdexcept>
#include <string>

namespace chuteflow::setup {

// Overlaps in an init file above this fraction of the smaller diameter are refused: their
// elastic energy would blow the packing apart at the first step.
inline constexpr double kInitOverlapBound = 0.05;

// One line naming the file, the row (as a line number of the file) and the problem.
class InitFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads and validates the grains: numbers finite, diameters positive, centres inside the
// channel (x is wrapped into [0, L)), overlaps with walls and between grains below
// kInitOverlapBound. Throws InitFileError.
core::Particles read_init_file(const std::string& path, const core::Channel& channel,
                               double diameter);

// The grains as an init file's text (x,y,z,vx,vy,vz,wx,wy,wz,d), x wrapped into [0, L):
// positions to 1e-8 relative (well below the contacts' overlaps of ~1e-4 D), velocities to
// six digits. read_init_file reads it back.
std::string init_file_text(const core::Particles& p, const core::Channel& channel);

} // namespace chuteflow::setup

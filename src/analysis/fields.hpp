#pragma once
// Averaged fields of a run: the (y, z) maps of fields.csv and the centre profile of
// profile.csv (produced by measure::FieldAccumulator, read by the analysis and writers).
#include <cstddef>
#include <vector>

namespace chuteflow::analysis {

// Averages of one family of bins: volume fraction, mass-averaged velocity, temperature
// T = 1/3 <|v - vbar|^2> (vbar the bin's average over the window). Velocities and T are 0
// where no mass was seen.
struct BinAverages {
    std::vector<double> nu, vx, vy, vz, T;
};

struct FieldMaps {
    std::size_t ny = 0, nz = 0;
    double bin_y = 0, bin_z = 0;
    BinAverages bins; // index iz * ny + iy
    // Bin centres.
    double y(std::size_t iy) const { return (static_cast<double>(iy) + 0.5) * bin_y; }
    double z(std::size_t iz) const { return (static_cast<double>(iz) + 0.5) * bin_z; }
};

struct Profile {
    double bin = 0;
    double band_lo = 0, band_hi = 0; // the y band averaged over
    BinAverages bins;                // index iz; centre (iz + 1/2) bin
};

} // namespace chuteflow::analysis

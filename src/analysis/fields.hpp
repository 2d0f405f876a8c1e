#pragma once
// Averaged fields of a run: the (y, z) maps of fields.csv and the centre profile of
// profile.csv (produced by measure::FieldAccumulator, read by the analysis and writers).
#include <array>
#include <cstddef>
#include <vector>

namespace chuteflow::analysis {

// The stress components kept, in this order (first index the force's, second the normal of
// the plane it crosses): the diagonal and upper triangle, then the three transposes. The
// contacts' part is not symmetric where a branch and its force point different ways (a
// grain's friction on the base: its x force crosses z planes, no z force crosses x planes);
// the kinetic part is, and is kept as its first six.
constexpr std::size_t kStressComponents = 9;
constexpr std::size_t kKineticComponents = 6;
constexpr std::array<const char*, kStressComponents> kStressNames = {"xx", "yy", "zz", "xy", "xz",
                                                                     "yz", "yx", "zx", "zy"};
// The kinetic component that goes with stress component k (its transpose past the sixth).
constexpr std::size_t kinetic_component(std::size_t k) {
    return k < 6 ? k : k - 3;
}
using StressFields = std::array<std::vector<double>, kStressComponents>;

// Averages of one family of bins: volume fraction, mass-averaged velocity, temperature
// T = 1/3 <|v - vbar|^2> (vbar the bin's average over the window). Velocities and T are 0
// where no mass was seen. The stress (compressive positive, mg/D^2; docs/rheology.md), its
// total and its kinetic part, is empty where the samples carried no contacts (a single-time
// map, a file without the columns).
struct BinAverages {
    std::vector<double> nu, vx, vy, vz, T;
    StressFields stress;
    std::array<std::vector<double>, kKineticComponents> stress_kinetic;
    bool has_stress() const { return !stress[0].empty(); }
};

struct FieldMaps {
    std::size_t ny = 0, nz = 0;
    double bin_y = 0, bin_z = 0;
    bool periodic_y = false; // the width wraps (for gradients across the seam)
    BinAverages bins;        // index iz * ny + iy
    // Bin centres.
    double y(std::size_t iy) const { return (static_cast<double>(iy) + 0.5) * bin_y; }
    double z(std::size_t iz) const { return (static_cast<double>(iz) + 0.5) * bin_z; }
};

struct Profile {
    double bin = 0;
    double band_lo = 0, band_hi = 0; // the y band averaged over
    BinAverages bins;                // index iz; centre (iz + 1/2) bin
};

// The load the grains put on the two side walls together, by the height of the contact
// point: force per unit height (mg/D), window means, index iz (centre (iz + 1/2) bin).
// Summed over z times the bin, the timeseries' walls_fx and walls_fz and the normal load.
struct WallProfile {
    double bin = 0;
    std::vector<double> fx, fz, normal; // normal: pressing on the walls (> 0)
};

} // namespace chuteflow::analysis

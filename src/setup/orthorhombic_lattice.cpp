#include "setup/orthorhombic_lattice.hpp"

#include "setup/packing_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace chuteflow::setup {

core::Particles orthorhombic_lattice(const OrthorhombicSpec& s) {
    std::array<std::size_t, 3> n{};
    for (int a = 0; a < 3; ++a)
        n[a] = static_cast<std::size_t>(std::floor((s.hi[a] - s.lo[a]) / s.spacing[a] + 1e-9)) + 1;
    const std::size_t sites = n[0] * n[1] * n[2];
    if (s.grains > sites)
        throw std::invalid_argument("the lattice has " + std::to_string(sites) + " sites for " +
                                    std::to_string(s.grains) + " grains");
    Random rng(s.seed);
    // Keep a seeded random subset of the sites, in site order.
    const std::vector<std::size_t> order = random_subset(sites, s.grains, rng);
    core::Particles p;
    const double sigma = std::sqrt(s.temperature);
    for (std::size_t k = 0; k < s.grains; ++k) {
        const std::size_t site = order[k];
        const std::size_t ix = site % n[0], iy = (site / n[0]) % n[1], iz = site / (n[0] * n[1]);
        p.add(s.lo[0] + ix * s.spacing[0], s.lo[1] + iy * s.spacing[1], s.lo[2] + iz * s.spacing[2],
              sigma * rng.normal(), sigma * rng.normal(), sigma * rng.normal(), 0, 0, 0,
              s.diameter);
    }
    remove_mean_velocity(p);
    return p;
}

} // namespace chuteflow::setup

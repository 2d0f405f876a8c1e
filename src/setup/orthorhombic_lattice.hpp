#pragma once
// An orthorhombic lattice of grains with given spacings inside a box, with sites deleted at
// random down to a grain count (the set-up of the LAMMPS comparison in docs/performance.md).
#include "core/particles.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chuteflow::setup {

struct OrthorhombicSpec {
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    std::array<double, 3> lo{0.5, 0.5, 0.5}; // first site
    std::array<double, 3> hi{1.0, 1.0, 1.0}; // sites up to here (inclusive)
    std::size_t grains = 0;                  // sites kept (<= sites in the box)
    double diameter = 1.0;
    double temperature = 0.0; // Gaussian velocities, mean removed
    std::uint64_t seed = 1;
};

// Throws std::invalid_argument if the box has fewer sites than grains.
core::Particles orthorhombic_lattice(const OrthorhombicSpec& spec);

} // namespace chuteflow::setup

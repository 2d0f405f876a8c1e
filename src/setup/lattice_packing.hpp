#pragma once
// The default initial state: grains on a loose orthorhombic lattice filling the channel
// from the base up, with small random velocities.
//
// Sites are at least 1.05 d_max apart in every direction (so no two grains touch, whatever
// their drawn diameters) and at least 0.025 d_max clear of the base and side walls. Full
// layers are stacked from the base; the top layer holds the remaining grains at randomly
// chosen sites. Velocities are Gaussian with variance `temperature` per component and the
// mean removed, so the flow starts from rest (V_0 = 0 up to the fluctuations).
#include "core/channel.hpp"
#include "core/particles.hpp"

#include <cstddef>
#include <cstdint>

namespace chuteflow::setup {

struct PackingSpec {
    core::Channel channel;
    std::size_t grains = 0;
    double diameter = 1.0;
    double polydispersity = 0.0; // diameters uniform in [d (1 - p), d (1 + p)]
    double temperature = 0.0;    // granular temperature of the initial velocities
    std::uint64_t seed = 1;
    double floor = 0.0; // where the base's top is: a bumpy base's glued grains' (2 r_b)
};

// Throws std::invalid_argument when the channel cannot hold a single grain.
core::Particles lattice_packing(const PackingSpec& spec);

} // namespace chuteflow::setup

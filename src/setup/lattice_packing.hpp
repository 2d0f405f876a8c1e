#pragma once
// The default initial state: grains on a loose orthorhombic lattice filling the channel
// from the base up, with small random velocities.
//
// Sites are at least 1.05 d_max apart in every direction (so no two grains touch, whatever
// their drawn diameters) and at least 0.025 d_max clear of the base and side walls. Full
// layers are stacked from the base; the top layer holds the remaining grains at randomly
// chosen sites. Velocities are Gaussian with variance `temperature` per component and the
// mean removed, so the flow starts from rest (V_0 = 0 up to the fluctuations).
#include "core/particles.hpp"
#include "setup/packing_spec.hpp"

namespace chuteflow::setup {

// Throws std::invalid_argument when the channel cannot hold a single grain.
core::Particles lattice_packing(const PackingSpec& spec);

} // namespace chuteflow::setup

#pragma once
// The glued grains of a bumpy base: a random monolayer of spheres of one diameter on z = 0.
//
// Disks of the grains' projected size cover kBaseCoverage of the base's area: drawn at
// random positions (x periodic; y periodic, or centres at least r_b from the side walls),
// then pushed apart pair by pair until no two overlap by more than 1e-6 d_b. A random
// monolayer of equal disks jams near a coverage of 0.84; at 0.80 the relaxation converges
// in channels at least ~3 d_b wide (narrower ones cannot hold it: refused), stays disordered
// (no hexagonal order is imposed), and leaves holes too small for a grain of the base's size
// to reach the plane beneath (tests/test_bumpy_base.cpp).
#include "core/channel.hpp"
#include "core/glued_bed.hpp"

#include <cstdint>

namespace chuteflow::setup {

inline constexpr double kBaseCoverage = 0.80;

// Throws std::invalid_argument if the relaxation does not converge.
core::BaseGrains random_monolayer(const core::Channel& channel, double diameter,
                                  std::uint64_t seed);

} // namespace chuteflow::setup

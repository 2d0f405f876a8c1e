#pragma once
// Pieces shared by the initial packings.
#include "core/particles.hpp"
#include "core/vec3.hpp"
#include "setup/packing_spec.hpp"
#include "setup/random.hpp"

#include <cstddef>
#include <vector>

namespace chuteflow::setup {

// A seeded random choice of `k` of the indices [0, n), in increasing order.
std::vector<std::size_t> random_subset(std::size_t n, std::size_t k, Random& rng);

// A grain's diameter, uniform in [d (1 - p), d (1 + p)].
double draw_diameter(const PackingSpec& spec, Random& rng);

// A grain's velocity, each component Gaussian of variance spec.temperature.
core::Vec3 draw_velocity(const PackingSpec& spec, Random& rng);

// Removes the mass-weighted mean velocity: the packing starts from rest as a whole.
void remove_mean_velocity(core::Particles& p);

// Multiplies every velocity and spin by `factor`: the same motion at another speed (a
// sheared flow's spins scale with its shear rate, as its velocities do).
void scale_motion(core::Particles& p, double factor);

} // namespace chuteflow::setup

#pragma once
// A disordered initial state (init.packing = "random"): grains at random, non-touching
// positions in a box over the base, a loose cloud that falls and packs under gravity.
//
// It is the lattice start's counterpart for checking that a flow forgets how it began (a
// lattice can seed ordered basal layers; this start holds no order). Random sequential
// addition: each grain, in turn, takes the first of uniform random positions that clears
// every grain already placed by kRandomPackingGap d_max and the walls and base by half
// that. The box spans the channel's length and width and a height holding the grains at a
// solid fraction kRandomPackingFraction (of the box from the base's top); velocities are
// drawn as the lattice's, the mean removed.
#include "core/particles.hpp"
#include "setup/packing_spec.hpp"

namespace chuteflow::setup {

inline constexpr double kRandomPackingFraction = 0.25;
inline constexpr double kRandomPackingGap = 0.05; // in largest diameters
// Tries for one grain before the packing gives up (at a fraction 0.25 a grain takes a few;
// random sequential addition of spheres jams near 0.38).
inline constexpr int kRandomPackingTries = 100000;

// Throws std::invalid_argument when the channel cannot hold a grain, or a grain finds no
// room within kRandomPackingTries.
core::Particles random_packing(const PackingSpec& spec);

} // namespace chuteflow::setup

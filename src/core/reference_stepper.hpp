#pragma once
// The specification of a step, as one plain loop: velocity Verlet (half kick, drift, loads,
// half kick), every pair of grains tested (no list, no cells, no threads, no fused passes),
// contact histories in maps keyed by the grains' ids, the base (flat, or bumpy: every glued
// grain tested) and the side walls. Slow (N^2 per step) and plainly right: the tests check
// Engine's fast path against it over short runs, to round-off, for every law and base; a new
// law or base is tried here first.
#include "core/boundaries.hpp"
#include "core/contact_laws.hpp"
#include "core/engine.hpp"
#include "core/observer.hpp"
#include "core/particles.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <utility>

namespace chuteflow::core {

class ReferenceStepper {
public:
    ReferenceStepper(const EngineParams& params, Particles initial);

    void step();
    const Particles& particles() const { return p_; } // positions wrapped into the cell
    // Forces of the grains on the boundaries at the current state.
    const BoundaryForces& boundary_forces() const { return boundary_; }

private:
    void compute_loads();
    template <class Law>
    void compute_loads(const LawPair<Law>& laws);
    void kick(double half_dt);

    EngineParams params_;
    Particles p_;
    ContactLaws laws_;
    Boundaries boundaries_; // the engine's types; every plane and glued grain tested
    // Contact history (the law's components) of each touching pair (lower id, higher id), as
    // seen from the lower id's grain, and of each grain (id) against each wall (0 base,
    // 1 y = 0, 2 y = W) and each glued base grain (3 + its index).
    using History = std::array<double, HistoryLayout::kMaxComponents>;
    std::map<std::pair<std::uint32_t, std::uint32_t>, History> pair_history_;
    std::map<std::pair<std::uint32_t, int>, History> wall_history_;
    BoundaryForces boundary_;
};

} // namespace chuteflow::core

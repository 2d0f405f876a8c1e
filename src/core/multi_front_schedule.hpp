#pragma once
// Several steps in one sweep over the grains, on one thread: the order of work of the
// multi-front schedule (its reasoning in multi_front_schedule.cpp). K fronts follow each
// other through the rows, front m computing step s + m's interactions (ContactPass) and
// kicking and drifting (VerletIntegrator) a chunk to s + m + 1 as soon as front m - 1 has
// drifted every grain the chunk's rows reach. The operations are those of K single steps in
// the same order; a sweep is kept only when it provably took the single steps' list
// decisions, else it is undone from a snapshot front 0 takes chunk by chunk.
#include "core/contact_history.hpp"
#include "core/contact_pass.hpp"
#include "core/engine_state.hpp"
#include "core/observer.hpp"
#include "core/particles.hpp"
#include "core/single_step_schedule.hpp"
#include "core/verlet_integrator.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace chuteflow::core {

class MultiFrontSchedule {
public:
    static constexpr int kMaxFronts = 8;
    static constexpr std::size_t kChunk = SingleStepSchedule::kChunk;

    // Each chunk's reach in the state's list (after a rebuild or a restore).
    void prepare(const EngineState& s);

    // How many steps a sweep may take from the state's step, the call's step `s` of `steps`:
    // each must be one nobody looks at (no observer reads its grains or contacts), and none
    // before the step an undone sweep set (fewer than 2: take single steps).
    int fronts_for(std::uint64_t step, std::uint64_t s, std::uint64_t steps,
                   std::span<Observer* const> observers) const;

    // What a sweep leaves for the list test (the engine's to apply).
    struct Sweep {
        int taken = 0;         // steps taken: `fronts`, fewer after an undone sweep, 0: none
        DisplacementSum last;  // the last step's displacement sums
        Vec3 mean_before_last; // the mean displacement after the step before it
        bool stale = false;    // the list after the last step
    };
    // A sweep of `fronts` steps from a drifted state whose mean displacement was
    // `previous_mean` one step earlier (the fronts' predictions follow its trend), with the
    // run's overlap bound and boundary slots in use.
    Sweep sweep(int fronts, EngineState& s, Vec3 previous_mean, const ContactPass& interactions,
                const VerletIntegrator& integrator, double overlap_limit, int slots, bool record);
    // Step m of the last kept sweep's boundary forces and overlap bound.
    const ThreadLoads& front_loads(int m) const { return fronts_[m].loads; }

    std::uint64_t steps() const { return steps_; }         // taken in kept sweeps
    std::uint64_t rollbacks() const { return rollbacks_; } // sweeps undone

private:
    void save_chunk(const EngineState& s, std::size_t first, std::size_t last, int slots);
    void roll_back(EngineState& s, const VerletIntegrator& integrator, int slots);

    struct Front {
        ThreadLoads loads;
        DisplacementSum total; // chunk sums folded in chunk order
        Vec3 reference;        // the c its list test used
    };
    std::array<Front, kMaxFronts> fronts_;
    std::vector<std::uint32_t> reach_; // per chunk: 1 + the largest partner of rows up to it
    struct Rollback {
        std::array<GrainVector<double>, 9> grain; // x, y, z, v, w
        ContactHistory pairs;                     // the list's histories
        BoundaryHistory boundary;                 // of the grains touching a boundary
    };
    Rollback rollback_;
    std::uint64_t steps_ = 0, rollbacks_ = 0;
    // No sweep before this step: after an undone one, the steps it could not take are taken
    // one at a time (a performance choice only: a kept sweep is bitwise the single steps).
    std::uint64_t multi_from_ = 0;
};

} // namespace chuteflow::core

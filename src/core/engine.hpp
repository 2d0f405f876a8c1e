#pragma once
// The step loop: velocity Verlet on translations and rotations, soft-sphere contacts
// between grains (Verlet list with skin) and with the flat base and side walls.
#include "core/boundaries.hpp"
#include "core/boundary_history.hpp"
#include "core/cell_grid.hpp"
#include "core/channel.hpp"
#include "core/contact_batch.hpp"
#include "core/contact_history.hpp"
#include "core/contact_laws.hpp"
#include "core/contact_pass.hpp"
#include "core/engine_params.hpp"
#include "core/engine_state.hpp"
#include "core/neighbor_list.hpp"
#include "core/observer.hpp"
#include "core/particles.hpp"
#include "core/skin_choice.hpp"
#include "core/vec3.hpp"
#include "core/verlet_integrator.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace chuteflow::core {

class Engine {
public:
    // Above this common displacement of the grains since the last rebuild, positions are wrapped
    // back into the primary cell (a rebuild) even though the list is still valid.
    static constexpr double kMaxCommonDisplacement = 2.0;

    // Throws std::invalid_argument for parameters the loop cannot run with.
    Engine(const EngineParams& params, Particles initial);

    // Continues from a saved state. Throws std::invalid_argument if it is inconsistent.
    Engine(const EngineParams& params, EngineState state);
    EngineState state() const;

    // Takes `steps` steps, calling each observer after each step.
    void advance(std::uint64_t steps, std::span<Observer* const> observers = {});

    const Particles& particles() const { return state_.particles; }
    const EngineParams& params() const { return params_; }
    std::uint64_t step() const { return state_.step; }
    double time() const { return static_cast<double>(state_.step) * params_.dt; }
    // Boundary forces at the current state (the last force evaluation).
    const BoundaryForces& boundary_forces() const { return state_.boundary; }
    // The state as an observer sees it between steps (boundary forces instantaneous).
    StepView view() const;
    std::uint64_t rebuilds() const { return state_.rebuilds; }
    // Steps taken inside multi-step sweeps, and sweeps discarded (see multi_step).
    std::uint64_t multi_steps() const { return multi_steps_; }
    std::uint64_t multi_step_rollbacks() const { return rollbacks_; }
    std::size_t neighbor_pairs() const { return state_.list.pairs(); }
    // The current list's skin (see EngineParams::skin).
    double list_skin() const { return state_.list_skin; }
    // Grain-grain contacts (overlapping pairs) of each grain at the current positions: the
    // coordination number of snapshots. Walls are not counted.
    std::vector<std::uint32_t> contact_counts() const;
    // Largest overlap / smaller diameter seen at the last force evaluation.
    double max_overlap_fraction() const { return state_.max_overlap; }

private:
    void rebuild();
    double widest_skin() const; // the channel's bound on the skin
    void balance_threads();
    void size_thread_buffers();
    void step_once(bool finish); // finish: end on whole-step velocities (see advance)
    template <bool kPendingKick>
    void drift_chunks(int thread, std::size_t from, std::size_t to);
    void kick_drift_pass(int thread);    // first half kick and drift of the thread's block
    void fold_displacements(int thread); // the block's chunk sums, in chunk order
    Vec3 mean_displacement(Vec3 sum) const;
    void combine_displacements(); // the threads' sums, in thread order
    void compute_forces();        // loads at the current positions (construction)
    void reset_loads(int thread);
    // Inside a parallel region of `threads`. With `drift`, each chunk of rows is kicked
    // twice (the step's second half kick, the next step's first) and drifted as soon as its
    // loads are complete, while its lines are in cache (see step_once).
    void force_pass(int thread, double kick, bool drift);
    void gather_forces(); // boundary loads, overlap bound
    void check_overlap(double max_overlap, std::uint64_t step) const;
    // Grain-grain and wall contacts of the thread's rows (and, with `drift`, the kick-drift
    // of each chunk whose loads are complete).
    void contact_forces(int thread, bool drift);
    // First grain of the thread's block that no earlier thread's rows reach, and the start of
    // its first chunk that they do not reach.
    std::size_t unshared_begin(int thread) const;
    std::size_t shared_end(int thread) const;
    // A chunk of a block that earlier threads' rows reach: its loads are complete only after
    // the barrier that ends the rows (see force_pass).
    struct SharedChunk {
        int thread;        // the block's
        std::size_t first; // its first grain
    };
    void finish_shared_chunk(SharedChunk chunk, double kick, bool drift);
    void check_positions() const;

    std::size_t row_reach(std::size_t first, std::size_t last) const;

    // Several steps in one sweep over the grains (engine_multi_step.cpp): K fronts follow
    // each other through the rows, front m computing step s + m's forces and drifting to
    // s + m + 1 a chunk as soon as front m - 1 has drifted every grain the chunk's rows reach.
    // The operations are those of K single steps in the same order; the sweep is kept only
    // when it provably took the single steps' list decisions, else it is undone.
    static constexpr int kMaxFronts = 8;
    int fronts_for(std::uint64_t s, std::uint64_t steps,
                   std::span<Observer* const> observers) const;
    int multi_step(int fronts); // the steps taken (fewer than `fronts` if it was undone)
    void save_chunk(std::size_t first, std::size_t last); // into rollback_, before front 0
    void roll_back();
    void update_reach();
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
    Vec3 previous_mean_displacement_{}; // state_.mean_displacement one step earlier (predicts the
                                        // next steps' c)
    std::uint64_t multi_steps_ = 0, rollbacks_ = 0;
    // No sweep before this step: after an undone one, the steps it could not take are taken
    // one at a time (a performance choice only: a kept sweep is bitwise the single steps).
    std::uint64_t multi_from_ = 0;

    EngineParams params_;
    EngineState state_;           // what a checkpoint saves (see state()); the rest derives from it
    ContactPass interactions_;    // the laws and the boundaries: a step's interactions
    VerletIntegrator integrator_; // the kicks and drifts of grain ranges
    CellGrid grid_;
    NeighborList list_builder_; // rebuilds state_.list
    std::vector<ThreadLoads> loads_;
    // Each thread's displacement sum and list test: its chunks' (kChunk grains each, from
    // the block's start), folded in chunk order, then the threads' in thread order, so the
    // sum's rounding is the same whichever pass drifted the grains.
    static constexpr std::size_t kChunk = 64;
    struct alignas(64) DriftPart {
        DisplacementSum total;
        std::vector<DisplacementSum> chunks;
    };
    std::vector<DriftPart> displacement_parts_;
    std::vector<SharedChunk> shared_chunks_; // every block's, in block order
    std::vector<double> work_;               // cumulative work estimate (balance_threads)
    bool list_unknown_ = false;              // a restored list of unknown skin: rebuild it
    bool stale_ = false;
    // Within `advance`: the grains were already kicked and drifted past the last force
    // evaluation (by the fused pass), so the next step starts with its forces.
    bool drifted_ = false;
    // The step being taken records its contacts (an observer reads them after it); they are
    // kept, in thread order, for the view of the step they were recorded at.
    bool record_contacts_ = false;
    std::vector<ContactForce> contacts_;
    std::uint64_t contacts_step_ = UINT64_MAX;
    double max_radius_ = 0.0;
};

} // namespace chuteflow::core

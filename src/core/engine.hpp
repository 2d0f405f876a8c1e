#pragma once
// The step loop: velocity Verlet on translations and rotations, soft-sphere contacts
// between grains (Verlet list with skin) and with the flat base and side walls.
#include "core/cell_grid.hpp"
#include "core/channel.hpp"
#include "core/contact_batch.hpp"
#include "core/contact_history.hpp"
#include "core/contact_laws.hpp"
#include "core/engine_params.hpp"
#include "core/glued_bed.hpp"
#include "core/neighbor_list.hpp"
#include "core/observer.hpp"
#include "core/particles.hpp"
#include "core/plane_wall.hpp"
#include "core/skin_choice.hpp"
#include "core/vec3.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace chuteflow::core {

// The contact history (the law's, core/contact_history.hpp) of each grain against each
// boundary: the flat planes (slots 0 .. 2: the base, y = 0, y = W; core/plane_wall.hpp) and,
// with a bumpy base, up to kBaseSlots glued base grains at once (slot s holds the contact with
// glued grain base_grain[s]); a bit per slot tells whether it is in use (most grains touch no
// boundary: they are skipped cheaply). Without a bumpy base the base slots' arrays are empty.
struct BoundaryHistory {
    static constexpr int kPlanes = static_cast<int>(ChannelPlanes::kMax);
    static constexpr int kBaseSlots = 5; // a grain on equal glued grains touches at most 3-4
    static constexpr int kSlots = kPlanes + kBaseSlots; // one bit each in `touching`
    std::array<ContactHistory, kSlots> slot; // grain i's contact in slot s: index i of slot[s]
    std::array<GrainVector<std::uint32_t>, kBaseSlots> base_grain;
    GrainVector<std::uint8_t> touching;
};

// Everything the step loop carries from one step to the next: a checkpoint of it continues
// the run bitwise identically (with the same thread count).
struct EngineState {
    std::uint64_t step = 0, rebuilds = 0;
    Particles particles;
    BoundaryHistory boundary_history;
    GrainVector<std::uint32_t> row_start, partner; // the neighbour list
    ContactHistory pair_history;                   // its pairs' histories
    GrainVector<double> x0, y0, z0;                // positions at the last rebuild
    Vec3 mean_displacement;                        // of the grains since the last rebuild
    double list_skin = 0;                          // the list's skin (0: unknown, rebuilt)
    std::uint64_t built_at = 0;                    // the step the list was built at
    BoundaryForces boundary;
    double max_overlap = 0;
    std::vector<std::size_t> block; // rows per thread
};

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

    const Particles& particles() const { return p_; }
    const EngineParams& params() const { return params_; }
    std::uint64_t step() const { return step_; }
    double time() const { return static_cast<double>(step_) * params_.dt; }
    // Boundary forces at the current state (the last force evaluation).
    const BoundaryForces& boundary_forces() const { return boundary_; }
    // The state as an observer sees it between steps (boundary forces instantaneous).
    StepView view() const;
    std::uint64_t rebuilds() const { return rebuilds_; }
    // Steps taken inside multi-step sweeps, and sweeps discarded (see multi_step).
    std::uint64_t multi_steps() const { return multi_steps_; }
    std::uint64_t multi_step_rollbacks() const { return rollbacks_; }
    std::size_t neighbor_pairs() const { return list_.pairs(); }
    double list_skin() const { return list_skin_; } // the current list's (see EngineParams::skin)
    // Grain-grain contacts (overlapping pairs) of each grain at the current positions: the
    // coordination number of snapshots. Walls are not counted.
    std::vector<std::uint32_t> contact_counts() const;
    // Largest overlap / smaller diameter seen at the last force evaluation.
    double max_overlap_fraction() const { return max_overlap_; }

private:
    void rebuild();
    double widest_skin() const; // the channel's bound on the skin
    void balance_threads();
    void size_thread_buffers();
    void step_once(bool finish); // finish: end on whole-step velocities (see advance)
    // A grain range's kick(s) and drift (see kick_drift_pass), with its displacement sum.
    struct DisplacementSum {
        Vec3 sum;             // of the displacements since the last rebuild
        double excursion = 0; // largest |displacement - c|^2 (with kExcursion)
        bool stale = false;   // some |displacement - c| > skin / 2, or NaN
    };
    template <bool kPendingKick, bool kExcursion = false>
    DisplacementSum kick_drift(std::size_t first, std::size_t last, Vec3 c);
    template <bool kPendingKick>
    void drift_chunks(int thread, std::size_t from, std::size_t to);
    void kick_drift_pass(int thread);    // first half kick and drift of the thread's block
    void fold_displacements(int thread); // the block's chunk sums, in chunk order
    static void fold(DisplacementSum& total, const DisplacementSum& chunk);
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
    void kick_grains(std::size_t first, std::size_t last, double kick);
    void check_positions() const;

    // What one thread accumulates besides its own block's loads: those on the grains
    // [first, first + fx.size()) past its block that its rows reach (an interface one cell
    // slab thick), and its share of the boundary forces.
    struct alignas(64) ThreadLoads { // a line of its own: threads update theirs side by side
        std::size_t first = 0;
        std::vector<double> fx, fy, fz, tx, ty, tz;
        BoundaryForces boundary;
        double max_overlap = 0.0;
        ContactBatch batch;                 // the closed contacts of the rows in progress
        std::vector<ContactForce> contacts; // recorded ones (record_contacts_), in row order
    };
    void contact_rows(std::size_t first, std::size_t last, std::size_t end, ThreadLoads& l);
    // The rows' scheduling in three passes (gather the touching pairs, the law in lanes on
    // the batch, add the loads where each reaction goes); the physics of each contact is
    // core/contact_kinematics.hpp's and the law's.
    template <class Law>
    void contact_rows(const LawPair<Law>& laws, std::size_t first, std::size_t last,
                      std::size_t end, ThreadLoads& l);
    template <class Law>
    void gather_contacts(std::size_t first, std::size_t last, ContactBatch& batch);
    template <class Law>
    void add_contact_loads(const Law& boundary_law, std::size_t first, std::size_t last,
                           std::size_t end, ThreadLoads& l);
    std::size_t row_reach(std::size_t first, std::size_t last) const;
    bool near_boundaries(std::size_t i) const;
    void set_up_base();
    template <class Law>
    void boundary_contacts(const Law& law, std::size_t i, ThreadLoads& loads, Vec3& force,
                           Vec3& torque, double& max_overlap);
    template <class Law>
    void base_grain_contacts(const Law& law, std::size_t i, ThreadLoads& loads, Vec3& force,
                             Vec3& torque, double& max_overlap);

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
        std::array<ContactHistory, BoundaryHistory::kSlots> boundary;
        std::array<GrainVector<std::uint32_t>, BoundaryHistory::kBaseSlots> base_grain;
        GrainVector<std::uint8_t> touching;
    };
    Rollback rollback_;
    Vec3 previous_mean_displacement_{}; // mean_displacement_ one step earlier (predicts the next
                                        // steps' c)
    std::uint64_t multi_steps_ = 0, rollbacks_ = 0;
    // No sweep before this step: after an undone one, the steps it could not take are taken
    // one at a time (a performance choice only: a kept sweep is bitwise the single steps).
    std::uint64_t multi_from_ = 0;

    EngineParams params_;
    Particles p_;
    ContactLaws laws_; // chosen once (params' materials); the loops visit it per chunk
    CellGrid grid_;
    NeighborList list_;
    ChannelPlanes planes_; // the flat boundaries (their history slots: 0, 1, ...)
    BoundaryHistory boundary_history_;
    BaseLookup base_lookup_;               // the glued grains by cell (bumpy base only)
    int slots_ = BoundaryHistory::kPlanes; // wall slots in use: kSlots with a bumpy base
    double base_top_ = 0.0;                // the glued grains' tops (0: a flat base)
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
    std::vector<std::size_t> block_;         // thread t owns rows [block_[t], block_[t + 1])
    std::vector<SharedChunk> shared_chunks_; // every block's, in block order
    std::vector<double> work_;               // cumulative work estimate (balance_threads)
    GrainVector<double> x0_, y0_, z0_;       // positions at the last rebuild
    double list_skin_ = 0.0;                 // the skin the list was built with
    std::uint64_t built_at_ = 0;             // the step the list was built at
    bool list_unknown_ = false;              // a restored list of unknown skin: rebuild it
    Vec3 mean_displacement_{};               // mean displacement since then (see kick_drift)
    bool stale_ = false;
    // Within `advance`: the grains were already kicked and drifted past the last force
    // evaluation (by the fused pass), so the next step starts with its forces.
    bool drifted_ = false;
    BoundaryForces boundary_;
    // The step being taken records its contacts (an observer reads them after it); they are
    // kept, in thread order, for the view of the step they were recorded at.
    bool record_contacts_ = false;
    std::vector<ContactForce> contacts_;
    std::uint64_t contacts_step_ = UINT64_MAX;
    double max_overlap_ = 0.0;
    double max_radius_ = 0.0;
    std::uint64_t step_ = 0;
    std::uint64_t rebuilds_ = 0;
};

} // namespace chuteflow::core

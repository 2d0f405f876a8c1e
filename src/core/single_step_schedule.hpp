#pragma once
// One step at a time on T threads: the order of work of the finished and of the fused step
// (the engine's step_once says which). The rows are split into one contiguous block per
// thread (EngineState::block); a thread computes its rows' interactions chunk by chunk
// (ContactPass), writing the loads on its own block directly and those on grains past it
// into its interface buffer (ThreadLoads). In the fused step each chunk of rows is followed
// by its grains' second half kick, the next step's first and the drift (VerletIntegrator)
// as soon as no row left reads or loads them (rows only reach later grains), while its lines
// are in cache; the chunks earlier threads' rows reach wait for the barrier. The
// displacement sums are kept per chunk and folded in chunk order, then thread order, so the
// list test rounds alike whichever pass drifted a grain.
#include "core/boundary_forces.hpp"
#include "core/contact_pass.hpp"
#include "core/engine_state.hpp"
#include "core/observer.hpp"
#include "core/verlet_integrator.hpp"

#include <cstddef>
#include <vector>

namespace chuteflow::core {

class SingleStepSchedule {
public:
    static constexpr std::size_t kChunk = 64; // grains per chunk (of rows, of drift)

    explicit SingleStepSchedule(int threads = 1)
        : threads_(threads), loads_(threads), parts_(threads) {}

    // The thread buffers and shared chunks for the state's blocks and list (after a rebuild
    // or a restore).
    void prepare(const EngineState& s);

    // Every grain's first half kick and drift, a pass of its own.
    void kick_drift(EngineState& s, const VerletIntegrator& integrator);
    // The loads at the current positions (reset to the weights first with `from_weights`),
    // then, with `drift`, the fused kicks and drift of every chunk, or else a kick of `kick`
    // (the step's second half kick; 0: none). With `record`, the contacts are kept.
    void forces(EngineState& s, const ContactPass& interactions, const VerletIntegrator& integrator,
                double kick, bool drift, bool record, bool from_weights = false);
    // The threads' displacement sums in thread order (after kick_drift, or forces with drift).
    DisplacementSum displacements() const;
    // The threads' shares of the boundary forces and of the overlap bound; with `contacts`,
    // their recorded contacts moved there in thread order.
    void gather(BoundaryForces& boundary, double& max_overlap, std::vector<ContactForce>* contacts);

private:
    // Inside the parallel region: thread t's rows (and fused drift), the barrier, its share
    // of the shared chunks, the second half kick of its block's other grains.
    void force_pass(int t, EngineState& s, const ContactPass& interactions,
                    const VerletIntegrator& integrator, double kick, bool drift, bool record);
    void contact_rows(int t, EngineState& s, const ContactPass& interactions,
                      const VerletIntegrator& integrator, bool drift, bool record);
    // A chunk of a block that earlier threads' rows reach: its loads are complete only after
    // the barrier that ends the rows.
    struct SharedChunk {
        int thread;        // the block's
        std::size_t first; // its first grain
    };
    void finish_shared_chunk(SharedChunk chunk, EngineState& s, const VerletIntegrator& integrator,
                             double kick, bool drift);
    template <bool kPendingKick>
    void drift_chunks(int t, EngineState& s, const VerletIntegrator& integrator, std::size_t from,
                      std::size_t to);
    void fold_displacements(int t); // the block's chunk sums, in chunk order
    // The first grain of thread t's block that no earlier thread's rows reach, and the start
    // of its first chunk that they do not reach (chunks count from the block's start).
    std::size_t unshared_begin(const EngineState& s, int t) const;
    std::size_t shared_end(const EngineState& s, int t) const;

    int threads_;
    std::vector<ThreadLoads> loads_;
    struct alignas(64) DriftPart { // a thread's displacement sums: its chunks', and their fold
        DisplacementSum total;
        std::vector<DisplacementSum> chunks;
    };
    std::vector<DriftPart> parts_;
    std::vector<SharedChunk> shared_chunks_; // every block's, in block order
};

} // namespace chuteflow::core

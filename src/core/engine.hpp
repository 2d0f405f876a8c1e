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
#include "core/multi_front_schedule.hpp"
#include "core/neighbor_list.hpp"
#include "core/observer.hpp"
#include "core/particles.hpp"
#include "core/single_step_schedule.hpp"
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
    // The flow's common drift past which the list is rebuilt (core/verlet_integrator.hpp).
    static constexpr double kMaxCommonDisplacement = core::kMaxCommonDisplacement;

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
    std::uint64_t multi_steps() const { return multi_.steps(); }
    std::uint64_t multi_step_rollbacks() const { return multi_.rollbacks(); }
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
    void prepare_schedules(); // for the state's blocks and list
    void check_positions() const;
    void step_once(bool finish); // finish: end on whole-step velocities (see advance)
    void compute_forces();       // loads at the current positions (construction)
    void gather_forces();        // boundary loads, overlap bound
    void check_overlap(double max_overlap, std::uint64_t step) const;
    // The list test after a drift of every grain: the mean displacement from their sum, the
    // list stale if a grain strayed or the flow as a whole drifted far.
    void accept_displacements(const DisplacementSum& total);
    // Several steps in one sweep when they can (MultiFrontSchedule): how many, and the sweep
    // with its list test applied (the steps taken; fewer than `fronts` if it was undone).
    int fronts_for(std::uint64_t s, std::uint64_t steps,
                   std::span<Observer* const> observers) const;
    int multi_step(int fronts);

    EngineParams params_;
    EngineState state_;           // what a checkpoint saves (see state()); the rest derives from it
    ContactPass interactions_;    // the laws and the boundaries: a step's interactions
    VerletIntegrator integrator_; // the kicks and drifts of grain ranges
    CellGrid grid_;
    NeighborList list_builder_;         // rebuilds state_.list
    SingleStepSchedule single_;         // the finished and fused steps, on params_.threads
    MultiFrontSchedule multi_;          // several steps a sweep (one thread)
    std::vector<double> work_;          // cumulative work estimate (balance_threads)
    Vec3 previous_mean_displacement_{}; // one step before state_.mean_displacement (the
                                        // multi-front predictions follow its trend)
    bool list_unknown_ = false;         // a restored list of unknown skin: rebuild it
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

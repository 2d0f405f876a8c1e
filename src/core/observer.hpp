#pragma once
// What the step loop shows to observers after each step: read-only state and the loads on
// the boundaries. Observers never reach into the engine.
#include "core/boundary_forces.hpp"
#include "core/particles.hpp"
#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace chuteflow::core {

// One contact of a force evaluation, as the stress needs it: the force on grain i and the
// branch vector from i's centre to the other grain's centre (minimum-imaged), or, against
// the base (a glued base grain included) or a side wall (j one of the k* below), to the
// contact point on that body's surface.
struct ContactForce {
    static constexpr std::uint32_t kBase = UINT32_MAX - 2, kLeftWall = UINT32_MAX - 1,
                                   kRightWall = UINT32_MAX;
    static constexpr std::uint32_t of(Body b) { return kBase + static_cast<std::uint32_t>(b); }
    std::uint32_t i, j;
    Vec3 force, branch;
    bool on_boundary() const { return j >= kBase; }
};

struct StepView {
    std::uint64_t step; // steps taken since t = 0
    double time;        // step * dt
    double dt;
    const Particles& particles;
    Vec3 gravity;
    // Boundary forces averaged over the step just taken with the integrator's own weights
    // (half of the force at its start, half at its end), so that summing them times dt
    // gives exactly the impulse the grains received from the boundaries.
    BoundaryForces step_boundary_forces;
    // Every contact of the force evaluation at this state, when an observer asked for them
    // for this step (Observer::reads_contacts); null otherwise.
    const std::vector<ContactForce>* contacts = nullptr;
};

class Observer {
public:
    virtual ~Observer() = default;
    virtual void on_step(const StepView& view) = 0;
    // Whether on_step will read the grains after step `step`. On the other steps the view's
    // grains are not a state of that step (the engine has already kicked and drifted them
    // towards the next, in the sweep that computed the step's forces); time, step and
    // boundary forces are always whole.
    virtual bool reads_grains(std::uint64_t step) const {
        (void)step;
        return true;
    }
    // Whether on_step will read the contacts after step `step` (a step it reads the grains
    // of): the engine then records them during that step's force evaluation (a cost paid on
    // those steps only).
    virtual bool reads_contacts(std::uint64_t step) const {
        (void)step;
        return false;
    }
};

} // namespace chuteflow::core

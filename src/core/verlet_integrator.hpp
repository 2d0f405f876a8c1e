#pragma once
// Velocity Verlet on translations and rotations, over ranges of grains: the half kicks, the
// drift with its share of the neighbour list's validity test, and the loads' reset to the
// weights. The schedules (core/*_schedule.*) decide which range gets what, and when;
// the operations on a grain are always these, in this order, so every schedule gives the same
// trajectory to the bit.
#include "core/engine_state.hpp"
#include "core/particles.hpp"
#include "core/vec3.hpp"

#include <algorithm>
#include <cstddef>

namespace chuteflow::core {

// A grain range's displacements since the last rebuild, as the list test reads them.
struct DisplacementSum {
    Vec3 sum;             // of the displacements
    double excursion = 0; // largest |displacement - c|^2 (kick_drift with kExcursion)
    bool stale = false;   // some |displacement - c| > skin / 2, or NaN
};
// Above this common displacement of the grains since the last rebuild, positions are wrapped
// back into the primary cell (a rebuild) even though the list is still valid.
inline constexpr double kMaxCommonDisplacement = 2.0;

// The grains' mean displacement from their sum (one rounding, wherever it is taken).
inline Vec3 mean_displacement(Vec3 sum, std::size_t grains) {
    return (1.0 / static_cast<double>(grains)) * sum;
}

// `chunk`'s into `total` (the schedules fold chunks in chunk order, then threads in thread
// order, so the sum rounds the same whichever pass drifted the grains).
inline void fold(DisplacementSum& total, const DisplacementSum& chunk) {
    total.sum += chunk.sum;
    total.excursion = std::max(total.excursion, chunk.excursion);
    total.stale = total.stale || chunk.stale;
}

class VerletIntegrator {
public:
    VerletIntegrator(double dt, Vec3 gravity) : dt_(dt), gravity_(gravity) {}

    // Grains [first, last) of the state: a half kick (with kPendingKick, the previous
    // step's second half kick first), the drift over dt, their loads reset to their weights,
    // and their share of the list's validity test. Two grains cannot have come closer by
    // more than |d_i - c| + |d_j - c| for their displacements d since the last build and any
    // common vector c; with c the mean displacement (one step old), a flow that moves as a
    // whole does not wear the skin out (a multi-step front passes its prediction of it, and
    // with kExcursion gets the largest |d - c|^2 back). A NaN also marks the list stale (and
    // is reported at the rebuild).
    template <bool kPendingKick, bool kExcursion = false>
    DisplacementSum kick_drift(EngineState& s, std::size_t first, std::size_t last, Vec3 c) const;
    // A kick over time h of grains [first, last): v += h F / m, w += h T / I.
    void kick(Particles& p, std::size_t first, std::size_t last, double h) const;
    // Their loads back to their weights alone.
    void reset_loads(Particles& p, std::size_t first, std::size_t last) const;

private:
    double dt_;
    Vec3 gravity_;
};

} // namespace chuteflow::core

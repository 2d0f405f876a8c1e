#pragma once
// Where one grain's boundary contacts put what they compute: the grain's force and torque,
// the reaction on the body it touches, the largest overlap, and the contact itself on the
// steps that record contacts. One sink serves every boundary type (core/plane_wall.hpp,
// core/glued_bed.hpp), so a new one adds only its geometry.
#include "core/boundary_forces.hpp"
#include "core/contact_law.hpp"
#include "core/observer.hpp"
#include "core/vec3.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace chuteflow::core {

struct BoundaryLoads {
    Vec3& force;  // on the grain, its loads so far included
    Vec3& torque; // likewise
    BoundaryForces& bodies;
    double& max_overlap;                 // fraction of the smaller diameter
    std::vector<ContactForce>* recorded; // null: the step records no contacts

    // Grain i (radius r) in a closed contact with `body`: the law's load c, the overlap as a
    // fraction of the smaller diameter, and (called only when contacts are recorded) the branch
    // from the grain's centre to the contact point.
    template <class Law, class Branch>
    [[gnu::always_inline]] void add(std::size_t i, double r, const ContactLoad& c, Body body,
                                    double overlap, Branch&& branch) {
        force += c.force;
        torque += r * c.torque_per_radius;
        if constexpr (Law::kRolling) torque += c.rolling_torque;
        bodies.on(body) += -c.force;
        if (recorded) [[unlikely]]
            record(*recorded,
                   {static_cast<std::uint32_t>(i), ContactForce::of(body), c.force, branch()});
        max_overlap = std::max(max_overlap, overlap);
    }

private:
    // Out of the loops' way: inlined there, the vector's growth path cost the two-thread
    // flowing protocol 4-5 % (measured in turns); the steps that record contacts are few.
    [[gnu::noinline, gnu::cold]] static void record(std::vector<ContactForce>& to,
                                                    const ContactForce& c) {
        to.push_back(c);
    }
};

} // namespace chuteflow::core

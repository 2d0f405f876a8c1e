#pragma once
// The flat boundaries of the channel as data: each a plane with the grains on the side its
// normal points to, and the body its reaction goes to; each holds its contacts' histories in
// its own slot of BoundaryHistory. The engine and the reference stepper loop over the same
// list (channel_planes), so a wall is added in one place.
#include "core/boundary_forces.hpp"
#include "core/boundary_history.hpp"
#include "core/boundary_loads.hpp"
#include "core/channel.hpp"
#include "core/contact_kinematics.hpp"
#include "core/particles.hpp"
#include "core/vec3.hpp"

#include <array>
#include <cstddef>
#include <limits>

namespace chuteflow::core {

struct PlaneWall {
    Vec3 normal;       // unit, into the grains' side
    double offset = 0; // the plane: normal . r = offset
    Body body = Body::base;
    // Signed distance of a point from the plane (> 0 on the grains' side). For the channel's
    // axis-aligned planes it is the coordinate itself (z, y, W - y), bitwise: the other
    // products are zeros.
    double distance(double x, double y, double z) const {
        return normal.x * x + normal.y * y + normal.z * z - offset;
    }
};

// The channel's planes, in history-slot order: the base z = 0, then, unless y is periodic,
// the walls y = 0 and y = W.
struct ChannelPlanes {
    static constexpr std::size_t kMax = BoundaryHistory::kPlanes; // one history slot each
    std::array<PlaneWall, kMax> plane;
    std::size_t count = 0;
    const PlaneWall* begin() const { return plane.data(); }
    const PlaneWall* end() const { return plane.data() + count; }

    // The cheap test the step loop runs on every grain before the exact one (distance < r):
    // the slab lo <= y, z and y <= hi inside which a grain of radius r + reach_z (reach_z: a
    // bed's glued grains above the base plane) touches no plane. It is wider than exact by a
    // rounding margin, so a grain it keeps out touches none for certain. Planes of the
    // channel only (normals along y or z); x is periodic.
    double y_lo = -std::numeric_limits<double>::infinity(), z_lo = y_lo;
    double y_hi = std::numeric_limits<double>::infinity();
    bool clear_of_all(double y, double z, double r, double reach_z) const {
        return z >= z_lo + (r + reach_z) && y >= y_lo + r && y <= y_hi - r;
    }

    // Grain i's contacts with the planes (plane w's history in slot w), with the wall law: an
    // opened contact's history is forgotten.
    template <class Law>
    void contacts(const Law& law, const Particles& p, std::size_t i, BoundaryHistory& history,
                  BoundaryLoads& out) const {
        const double r = p.radius[i];
        BoundaryHistory::Mask& touching = history.touching[i];
        for (std::size_t w = 0; w < count; ++w) {
            const PlaneWall& wall = plane[w];
            const double distance = wall.distance(p.x[i], p.y[i], p.z[i]);
            const auto bit = BoundaryHistory::bit(static_cast<int>(w));
            ContactHistory& store = history.slot[w];
            if (distance >= r) {
                if (touching & bit) {
                    store.clear(i);
                    touching &= static_cast<BoundaryHistory::Mask>(~bit);
                }
                continue;
            }
            LawHistory<Law> h = load_history<Law>(store, i);
            const ContactLoad c =
                plane_load(law, wall.normal, distance, r, {p.vx[i], p.vy[i], p.vz[i]},
                           {p.wx[i], p.wy[i], p.wz[i]}, p.mass[i], h);
            store_history<Law>(h, store, i);
            touching |= bit;
            // The branch: to the contact point on the wall's plane.
            out.add<Law>(i, r, c, wall.body, (r - distance) / (2.0 * r),
                         [&] { return -distance * wall.normal; });
        }
    }
};

inline ChannelPlanes channel_planes(const Channel& c) {
    ChannelPlanes p;
    const double margin = 1e-9 * (1.0 + c.width); // far above the rounding of W - y
    p.plane[p.count++] = {{0.0, 0.0, 1.0}, 0.0, Body::base};
    p.z_lo = margin;
    if (!c.periodic_y) {
        p.plane[p.count++] = {{0.0, 1.0, 0.0}, 0.0, Body::left_wall};
        p.plane[p.count++] = {{0.0, -1.0, 0.0}, -c.width, Body::right_wall};
        p.y_lo = margin;
        p.y_hi = c.width - margin;
    }
    return p;
}

} // namespace chuteflow::core

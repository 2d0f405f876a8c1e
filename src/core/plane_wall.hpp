#pragma once
// The flat boundaries of the channel as data: each a plane with the grains on the side its
// normal points to, and the body its reaction goes to. The engine and the reference stepper
// loop over the same list (channel_planes), so a wall is added in one place.
#include "core/channel.hpp"
#include "core/observer.hpp"
#include "core/vec3.hpp"

#include <array>
#include <cstddef>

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
    static constexpr std::size_t kMax = 3;
    std::array<PlaneWall, kMax> plane;
    std::size_t count = 0;
    const PlaneWall* begin() const { return plane.data(); }
    const PlaneWall* end() const { return plane.data() + count; }
};

inline ChannelPlanes channel_planes(const Channel& c) {
    ChannelPlanes p;
    p.plane[p.count++] = {{0.0, 0.0, 1.0}, 0.0, Body::base};
    if (!c.periodic_y) {
        p.plane[p.count++] = {{0.0, 1.0, 0.0}, 0.0, Body::left_wall};
        p.plane[p.count++] = {{0.0, -1.0, 0.0}, -c.width, Body::right_wall};
    }
    return p;
}

} // namespace chuteflow::core

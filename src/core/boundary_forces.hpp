#pragma once
// The loads the grains put on the bodies around them: the base, the side walls.
#include "core/vec3.hpp"

#include <cstdint>

namespace chuteflow::core {

// The bodies besides the grains that take the grains' reactions: the base (its plane and any
// glued grains), the side wall at y = 0 and the one at y = W.
enum class Body : std::uint8_t { base, left_wall, right_wall };

// Forces exerted by the grains on the base and on each side wall (mg).
struct BoundaryForces {
    Vec3 base;
    Vec3 left;  // the wall at y = 0
    Vec3 right; // the wall at y = W
    Vec3& on(Body b) { return b == Body::base ? base : b == Body::left_wall ? left : right; }
    Vec3 walls() const { return left + right; }
    // Normal load the grains put on the side walls (> 0 when they press on them).
    double walls_normal() const { return right.y - left.y; }
    BoundaryForces& operator+=(const BoundaryForces& o) {
        base += o.base;
        left += o.left;
        right += o.right;
        return *this;
    }
};
inline BoundaryForces operator*(double s, const BoundaryForces& f) {
    return {s * f.base, s * f.left, s * f.right};
}

} // namespace chuteflow::core

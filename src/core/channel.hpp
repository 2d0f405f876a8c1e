#pragma once
// The inclined channel: periodic in x (length L), side walls at y = 0 and y = W (or periodic
// in y), a flat base at z = 0 and an open top.
#include "core/lanes.hpp"

#include <cmath>

namespace chuteflow::core {

struct Channel {
    double length = 20.0;
    double width = 68.0;
    bool periodic_y = false;

    // Nearest periodic image of a separation vector's in-plane components, for separations
    // shorter than 1.5 periods (positions are wrapped at every neighbour-list rebuild and
    // listed pairs are within L/2 of each other): one conditional shift, no rounding.
    void minimum_image(double& dx, double& dy) const {
        dx = nearest(dx, length);
        if (periodic_y) dy = nearest(dy, width);
    }
    // Along one period, for a double or a pack of them (the neighbour list's scan): the same
    // operations, picked per lane where the scalar form would branch.
    template <class T>
    [[gnu::always_inline]] static T nearest(T d, double period) {
        d = choose(d > 0.5 * period, d - period, d);
        return choose(d < -0.5 * period, d + period, d);
    }
    // Brings a position back into the primary cell [0, L) (x [0, W) in y if periodic).
    void wrap(double& x, double& y) const {
        x -= length * std::floor(x / length);
        if (periodic_y) y -= width * std::floor(y / width);
    }
    // wrap, and strictly inside: a tiny negative x rounds to exactly L there, taken to 0
    // (for written positions; the engine's own wrap is left as it is, bitwise).
    void wrap_into_cell(double& x, double& y) const {
        wrap(x, y);
        if (x >= length) x = 0.0;
        if (periodic_y && y >= width) y = 0.0;
    }
};

} // namespace chuteflow::core

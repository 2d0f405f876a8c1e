#pragma once
// The inclined channel: periodic in x (length L), side walls at y = 0 and y = W (or periodic
// in y), a flat base at z = 0 and an open top.
#include <cmath>

namespace chuteflow::core {

struct Channel {
    double length = 20.0;
    double width = 68.0;
    bool periodic_y = false;

    // Nearest periodic image of a separation vector's in-plane components.
    void minimum_image(double& dx, double& dy) const {
        dx -= length * std::nearbyint(dx / length);
        if (periodic_y) dy -= width * std::nearbyint(dy / width);
    }
    // Brings a position back into the primary cell [0, L) (x [0, W) in y if periodic).
    void wrap(double& x, double& y) const {
        x -= length * std::floor(x / length);
        if (periodic_y) y -= width * std::floor(y / width);
    }
};

} // namespace chuteflow::core

#include "setup/glued_monolayer.hpp"

#include "setup/random.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace chuteflow::setup {

core::BaseGrains random_monolayer(const core::Channel& channel, double diameter,
                                  std::uint64_t seed) {
    const double r = 0.5 * diameter;
    const double area = channel.length * channel.width;
    const auto n =
        static_cast<std::size_t>(std::llround(kBaseCoverage * area / (std::numbers::pi * r * r)));
    // Centres across: the whole period, or clear of the side walls.
    const double y_lo = channel.periodic_y ? 0.0 : r;
    const double y_hi = channel.periodic_y ? channel.width : channel.width - r;
    if (n == 0 || y_hi <= y_lo)
        throw std::invalid_argument("the base cannot hold a glued grain of diameter " +
                                    std::to_string(diameter));
    core::BaseGrains base;
    base.radius = r;
    Random rng(seed ^ 0xba5eba5eULL); // its own stream: the grains' draws stay as they were
    for (std::size_t b = 0; b < n; ++b) {
        base.x.push_back(channel.length * rng.uniform());
        base.y.push_back(y_lo + (y_hi - y_lo) * rng.uniform());
    }
    // Push overlapping pairs apart (each by half its overlap, in a fixed order), finding them
    // through the engine's lookup of glued grains rebuilt at each sweep, until the largest
    // overlap is below 1e-6 d.
    for (int sweep = 0; sweep < 20000; ++sweep) {
        const core::BaseLookup lookup(channel, base, diameter);
        double worst = 0.0;
        for (std::size_t a = 0; a < n; ++a) {
            lookup.for_each_candidate(base.x[a], base.y[a], [&](std::uint32_t b) {
                if (b <= a) return;
                double ex = base.x[a] - base.x[b], ey = base.y[a] - base.y[b];
                channel.minimum_image(ex, ey);
                const double d2 = ex * ex + ey * ey;
                if (d2 >= diameter * diameter) return;
                const double d = std::sqrt(d2);
                const double overlap = diameter - d;
                worst = std::max(worst, overlap);
                // Coincident centres: part along x.
                const double ux = d > 0 ? ex / d : 1.0, uy = d > 0 ? ey / d : 0.0;
                base.x[a] += 0.5 * overlap * ux;
                base.y[a] += 0.5 * overlap * uy;
                base.x[b] -= 0.5 * overlap * ux;
                base.y[b] -= 0.5 * overlap * uy;
            });
        }
        for (std::size_t b = 0; b < n; ++b) {
            double& x = base.x[b];
            double& y = base.y[b];
            channel.wrap(x, y);
            if (!channel.periodic_y) y = std::clamp(y, y_lo, y_hi);
        }
        if (worst < 1e-6 * diameter) return base;
    }
    throw std::invalid_argument(
        "a monolayer of glued grains of diameter " + std::to_string(diameter) +
        " covering 0.80 of the base cannot be relaxed without overlaps (a channel narrower than "
        "about 3 of them cannot hold it)");
}

} // namespace chuteflow::setup

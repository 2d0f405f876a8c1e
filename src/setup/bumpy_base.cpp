#include "setup/bumpy_base.hpp"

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
    // Push overlapping pairs apart (each by half its overlap, in a fixed order) through a
    // grid of cells one diameter wide, until the largest overlap is below 1e-6 d.
    const int nx = std::max(1, static_cast<int>(channel.length / diameter));
    const int ny = std::max(1, static_cast<int>(channel.width / diameter));
    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx) * ny);
    const auto cell_of = [&](double x, double y) {
        const int cx = std::min(nx - 1, static_cast<int>(x / channel.length * nx));
        const int cy = std::clamp(static_cast<int>(y / channel.width * ny), 0, ny - 1);
        return std::make_pair(cx, cy);
    };
    for (int sweep = 0; sweep < 20000; ++sweep) {
        for (auto& c : cells) c.clear();
        for (std::size_t b = 0; b < n; ++b) {
            const auto [cx, cy] = cell_of(base.x[b], base.y[b]);
            cells[static_cast<std::size_t>(cy) * nx + cx].push_back(static_cast<std::uint32_t>(b));
        }
        double worst = 0.0;
        for (std::size_t a = 0; a < n; ++a) {
            const auto [cx, cy] = cell_of(base.x[a], base.y[a]);
            for (int dy = -1; dy <= 1; ++dy) {
                int ky = cy + dy;
                if (ky < 0 || ky >= ny) {
                    if (!channel.periodic_y) continue;
                    ky = (ky + ny) % ny;
                }
                for (int dx = -1; dx <= 1; ++dx) {
                    const int kx = (cx + dx + nx) % nx;
                    if ((nx < 3 && dx == 1) || (ny < 3 && dy == 1)) continue; // no cell twice
                    for (std::uint32_t b : cells[static_cast<std::size_t>(ky) * nx + kx]) {
                        if (b <= a) continue;
                        double ex = base.x[a] - base.x[b], ey = base.y[a] - base.y[b];
                        channel.minimum_image(ex, ey);
                        const double d2 = ex * ex + ey * ey;
                        if (d2 >= diameter * diameter) continue;
                        const double d = std::sqrt(d2);
                        const double overlap = diameter - d;
                        worst = std::max(worst, overlap);
                        // Coincident centres: part along x.
                        const double ux = d > 0 ? ex / d : 1.0, uy = d > 0 ? ey / d : 0.0;
                        base.x[a] += 0.5 * overlap * ux;
                        base.y[a] += 0.5 * overlap * uy;
                        base.x[b] -= 0.5 * overlap * ux;
                        base.y[b] -= 0.5 * overlap * uy;
                    }
                }
            }
        }
        for (std::size_t b = 0; b < n; ++b) {
            double& x = base.x[b];
            double& y = base.y[b];
            channel.wrap(x, y);
            if (!channel.periodic_y) y = std::clamp(y, y_lo, y_hi);
        }
        if (worst < 1e-6 * diameter) return base;
    }
    throw std::invalid_argument("the bumpy base's relaxation did not converge");
}

} // namespace chuteflow::setup

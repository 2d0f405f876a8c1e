#include "setup/lattice_packing.hpp"

#include "setup/packing_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace chuteflow::setup {

namespace {
constexpr double kSpacing = 1.05; // site spacing, in largest diameters
constexpr double kMargin = 0.025; // clearance from the walls, in largest diameters

// Site coordinates along one horizontal axis of extent `extent`.
std::vector<double> axis_sites(double extent, double d_max, bool periodic) {
    std::vector<double> sites;
    const double s = kSpacing * d_max;
    if (periodic) {
        const int n = static_cast<int>(std::floor(extent / s));
        for (int k = 0; k < n; ++k) sites.push_back((k + 0.5) * extent / n);
        return sites;
    }
    const double lo = (0.5 + kMargin) * d_max, usable = extent - 2.0 * lo;
    if (usable < 0.0) return sites;
    const int n = static_cast<int>(std::floor(usable / s)) + 1;
    for (int k = 0; k < n; ++k) sites.push_back(n == 1 ? 0.5 * extent : lo + k * usable / (n - 1));
    return sites;
}
} // namespace

core::Particles lattice_packing(const PackingSpec& spec) {
    const double d_max = spec.diameter * (1.0 + spec.polydispersity);
    const auto xs = axis_sites(spec.channel.length, d_max, true);
    const auto ys = axis_sites(spec.channel.width, d_max, spec.channel.periodic_y);
    if (xs.empty() || ys.empty())
        throw std::invalid_argument("the channel is too small to hold a grain of diameter " +
                                    std::to_string(d_max));
    const std::size_t per_layer = xs.size() * ys.size();
    const std::size_t full_layers = spec.grains / per_layer;
    const std::size_t remainder = spec.grains % per_layer;

    Random rng(spec.seed);
    // Sites of the partial top layer: a seeded random choice of `remainder` sites.
    const std::vector<std::size_t> top = random_subset(per_layer, remainder, rng);

    core::Particles p;
    const double z0 = spec.floor + (0.5 + kMargin) * d_max, dz = kSpacing * d_max;
    auto place = [&](std::size_t layer, std::size_t site) {
        const double d = draw_diameter(spec, rng);
        const core::Vec3 v = draw_velocity(spec, rng);
        p.add(xs[site % xs.size()], ys[site / xs.size()], z0 + layer * dz, v.x, v.y, v.z, 0, 0, 0,
              d);
    };
    for (std::size_t layer = 0; layer < full_layers; ++layer)
        for (std::size_t site = 0; site < per_layer; ++site) place(layer, site);
    for (std::size_t k = 0; k < remainder; ++k) place(full_layers, top[k]);

    remove_mean_velocity(p); // the flow starts from rest
    return p;
}

} // namespace chuteflow::setup

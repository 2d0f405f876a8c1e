#include "setup/random_packing.hpp"

#include "setup/packing_helpers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace chuteflow::setup {

namespace {
// The placed grains by cell, cells one largest diameter plus the gap wide: a grain can be
// too close only to grains of its own and the adjacent cells. Hashed, since a long dilute
// channel can have far more cells than grains.
class PlacedGrains {
public:
    PlacedGrains(const core::Channel& channel, double cell, double floor)
        : channel_(channel), floor_(floor),
          nx_(std::max<std::int64_t>(1, static_cast<std::int64_t>(channel.length / cell))),
          ny_(channel.periodic_y
                  ? std::max<std::int64_t>(1, static_cast<std::int64_t>(channel.width / cell))
                  : 0),
          cell_x_(channel.length / static_cast<double>(nx_)),
          cell_y_(channel.periodic_y ? channel.width / static_cast<double>(ny_) : cell),
          cell_z_(cell) {}

    // Whether a grain of radius r at (x, y, z) keeps `gap` clear of every placed grain.
    bool clear(double x, double y, double z, double r, double gap) const {
        const Key c = key(x, y, z);
        for (std::int64_t i = -1; i <= 1; ++i)
            for (std::int64_t j = -1; j <= 1; ++j)
                for (std::int64_t k = -1; k <= 1; ++k) {
                    const auto it = cells_.find(wrapped({c[0] + i, c[1] + j, c[2] + k}));
                    if (it == cells_.end()) continue;
                    for (const std::uint32_t g : it->second) {
                        double dx = x - x_[g], dy = y - y_[g];
                        const double dz = z - z_[g];
                        channel_.minimum_image(dx, dy);
                        const double reach = r + r_[g] + gap;
                        if (dx * dx + dy * dy + dz * dz < reach * reach) return false;
                    }
                }
        return true;
    }
    void add(double x, double y, double z, double r) {
        cells_[key(x, y, z)].push_back(static_cast<std::uint32_t>(x_.size()));
        x_.push_back(x), y_.push_back(y), z_.push_back(z), r_.push_back(r);
    }

private:
    using Key = std::array<std::int64_t, 3>;
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            std::uint64_t h = 0;
            for (const std::int64_t v : k)
                h = (h ^ static_cast<std::uint64_t>(v)) * 0x100000001b3ULL + 0x9e3779b97f4a7c15ULL;
            return static_cast<std::size_t>(h);
        }
    };
    Key key(double x, double y, double z) const {
        return wrapped({static_cast<std::int64_t>(x / cell_x_),
                        static_cast<std::int64_t>(y / cell_y_),
                        static_cast<std::int64_t>((z - floor_) / cell_z_)});
    }
    // Periodic directions wrap (cells past a wall or below the base are simply empty).
    Key wrapped(Key k) const {
        k[0] = ((k[0] % nx_) + nx_) % nx_;
        if (ny_ > 0) k[1] = ((k[1] % ny_) + ny_) % ny_;
        return k;
    }

    core::Channel channel_;
    double floor_;
    std::int64_t nx_, ny_; // ny_ 0: not periodic in y
    double cell_x_, cell_y_, cell_z_;
    std::unordered_map<Key, std::vector<std::uint32_t>, KeyHash> cells_;
    std::vector<double> x_, y_, z_, r_;
};
} // namespace

core::Particles random_packing(const PackingSpec& spec) {
    const double d_max = spec.diameter * (1.0 + spec.polydispersity);
    const double gap = kRandomPackingGap * d_max;
    const core::Channel& ch = spec.channel;
    if (!ch.periodic_y && ch.width < d_max + gap)
        throw std::invalid_argument("the channel is too small to hold a grain of diameter " +
                                    std::to_string(d_max));
    Random rng(spec.seed);
    std::vector<double> diameters(spec.grains);
    for (double& d : diameters) d = draw_diameter(spec, rng);
    double volume = 0;
    for (const double d : diameters) volume += std::numbers::pi / 6.0 * d * d * d;
    // The box over the base: at least one largest grain high.
    const double height =
        std::max(volume / (kRandomPackingFraction * ch.length * ch.width), d_max + gap);

    PlacedGrains placed(ch, d_max + gap, spec.floor);
    core::Particles p;
    for (std::size_t g = 0; g < spec.grains; ++g) {
        const double d = diameters[g], r = 0.5 * d, wall = r + 0.5 * gap;
        const double y_lo = ch.periodic_y ? 0.0 : wall;
        const double y_span = ch.periodic_y ? ch.width : ch.width - 2.0 * wall;
        const double z_lo = spec.floor + wall, z_span = height - 2.0 * wall;
        int tries = 0;
        double x, y, z;
        do {
            if (++tries > kRandomPackingTries)
                throw std::invalid_argument("the random packing found no room for grain " +
                                            std::to_string(g + 1) + " of " +
                                            std::to_string(spec.grains) + " in " +
                                            std::to_string(kRandomPackingTries) + " tries");
            x = ch.length * rng.uniform();
            y = y_lo + y_span * rng.uniform();
            z = z_lo + z_span * rng.uniform();
        } while (!placed.clear(x, y, z, r, gap));
        placed.add(x, y, z, r);
        const core::Vec3 v = draw_velocity(spec, rng);
        p.add(x, y, z, v.x, v.y, v.z, 0, 0, 0, d);
    }
    remove_mean_velocity(p); // the flow starts from rest
    return p;
}

} // namespace chuteflow::setup

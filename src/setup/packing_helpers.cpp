#include "setup/packing_helpers.hpp"

#include <algorithm>
#include <numeric>

namespace chuteflow::setup {

std::vector<std::size_t> random_subset(std::size_t n, std::size_t k, Random& rng) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = 0; i < k; ++i) std::swap(order[i], order[i + rng.below(n - i)]);
    order.resize(k);
    std::sort(order.begin(), order.end());
    return order;
}

void remove_mean_velocity(core::Particles& p) {
    double m = 0, px = 0, py = 0, pz = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        m += p.mass[i];
        px += p.mass[i] * p.vx[i];
        py += p.mass[i] * p.vy[i];
        pz += p.mass[i] * p.vz[i];
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.vx[i] -= px / m;
        p.vy[i] -= py / m;
        p.vz[i] -= pz / m;
    }
}

} // namespace chuteflow::setup

#include "setup/packing_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace chuteflow::setup {

// The first k steps of a Fisher-Yates shuffle of [0, n), with the permutation held as the
// entries it moved (a map of at most 2k) instead of n of them: a layer of a long, dilute
// channel can have far more sites than grains (the fuzzer found 3e8 sites for 999 grains).
std::vector<std::size_t> random_subset(std::size_t n, std::size_t k, Random& rng) {
    std::unordered_map<std::size_t, std::size_t> moved;
    const auto at = [&](std::size_t i) {
        const auto it = moved.find(i);
        return it == moved.end() ? i : it->second;
    };
    std::vector<std::size_t> chosen(k);
    for (std::size_t i = 0; i < k; ++i) {
        const std::size_t j = i + rng.below(n - i);
        const std::size_t vi = at(i), vj = at(j);
        moved[j] = vi;
        chosen[i] = vj; // entry i is final: later steps only swap entries past it
    }
    std::sort(chosen.begin(), chosen.end());
    return chosen;
}

double draw_diameter(const PackingSpec& spec, Random& rng) {
    return spec.diameter * (1.0 + spec.polydispersity * (2.0 * rng.uniform() - 1.0));
}

core::Vec3 draw_velocity(const PackingSpec& spec, Random& rng) {
    const double sigma = std::sqrt(spec.temperature);
    // One draw per statement: the sequence of draws is part of the seed's contract.
    const double vx = sigma * rng.normal();
    const double vy = sigma * rng.normal();
    const double vz = sigma * rng.normal();
    return {vx, vy, vz};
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

void scale_motion(core::Particles& p, double factor) {
    for (auto* v : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
        for (double& x : *v) x *= factor;
}

} // namespace chuteflow::setup

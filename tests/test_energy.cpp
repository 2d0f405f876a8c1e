// An elastic (e = 1), frictionless gas under vertical gravity between the base and side
// walls conserves its total energy: kinetic + gravitational + elastic energy of overlaps.
// Velocity Verlet keeps the energy error bounded, of order (dt omega)^2 ~ 4e-3 of the
// energy stored in the contacts at any instant: the total is checked to 2e-4.
#include "core/engine.hpp"
#include "fixtures.hpp"
#include "setup/lattice_packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace chuteflow;
using namespace chuteflow::testing;

namespace {
double total_energy(const core::Engine& engine) {
    const auto& p = engine.particles();
    const auto& prm = engine.params();
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
        const double w2 = p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i];
        e +=
            0.5 * p.mass[i] * v2 + 0.5 * w2 / p.inv_inertia[i] - p.mass[i] * prm.gravity.z * p.z[i];
        const double r = p.radius[i];
        const double wall_gap[3] = {p.z[i], p.y[i], prm.channel.width - p.y[i]};
        for (double h : wall_gap)
            if (h < r) e += 0.5 * prm.boundary_contact.stiffness * (r - h) * (r - h);
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
            const double dz = p.z[i] - p.z[j];
            prm.channel.minimum_image(dx, dy);
            const double overlap = r + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
            if (overlap > 0) e += 0.5 * prm.grain_contact.stiffness * overlap * overlap;
        }
    }
    return e;
}
} // namespace

TEST(Energy, ElasticFrictionlessGasConservesTotalEnergy) {
    auto params = paper_params();
    params.channel = {8.0, 8.0, false};
    params.grain_contact = material(1.0, 0.0);
    params.boundary_contact = material(1.0, 0.0);
    params.gravity = {0, 0, -1};
    params.dt = core::LinearSpringDashpot::contact_time(2e5, 1.0, 0.5) / 50;
    setup::PackingSpec spec{params.channel, 300, 1.0, 0.0, 4.0, 7};
    core::Engine engine(params, setup::lattice_packing(spec));
    const double e0 = total_energy(engine);
    double worst = 0;
    for (int k = 0; k < 40; ++k) {
        engine.advance(static_cast<std::uint64_t>(0.25 / params.dt));
        worst = std::max(worst, std::abs(total_energy(engine) - e0) / e0);
    }
    EXPECT_LT(worst, 2e-4);
    std::cout << "elastic gas: worst relative energy error " << worst << " over 10 time units\n";
    EXPECT_GT(engine.rebuilds(), 50u); // the gas did move and collide
}

TEST(Energy, DissipativeGasLosesEnergyInProportionToOneMinusESquared) {
    // The gas of the test above, frictionless, elastic walls, no gravity: only grain-grain
    // collisions dissipate, each losing (1 - e_c^2) of its normal relative kinetic energy
    // (e_c the clamped law's restitution). Over a first stretch short enough that the two
    // gases still collide alike (0.015: they lose 2-7 % of their energy), the losses stand
    // as 1 - e_c^2: e = 0.5 loses 3.74 times what e = 0.9 does (measured: 3.97; collisions
    // still in progress at the end make the few %). The 15 % band excludes a loss that does
    // not grow with 1 - e (ratio 1) and one linear in it (ratio 5).
    const auto loss = [](double e) {
        auto params = paper_params();
        params.channel = {8.0, 8.0, false};
        params.grain_contact = material(e, 0.0);
        params.boundary_contact = material(1.0, 0.0);
        params.gravity = {0, 0, 0};
        params.dt = core::LinearSpringDashpot::contact_time(2e5, e, 0.5) / 50;
        setup::PackingSpec spec{params.channel, 300, 1.0, 0.0, 4.0, 7};
        core::Engine engine(params, setup::lattice_packing(spec));
        const double e0 = total_energy(engine);
        engine.advance(static_cast<std::uint64_t>(0.015 / params.dt));
        return (e0 - total_energy(engine)) / e0;
    };
    const double strong = loss(0.5), weak = loss(0.9);
    const auto c = [](double e) {
        const double ec = core::LinearSpringDashpot::clamped_restitution(e);
        return 1.0 - ec * ec;
    };
    std::cout << "dissipative gas: lost " << strong << " (e 0.5) and " << weak
              << " (e 0.9) of its energy over 0.015; ratio " << strong / weak << " against "
              << c(0.5) / c(0.9) << "\n";
    EXPECT_GT(weak, 0.0);
    EXPECT_LT(strong, 0.2); // still the first stretch
    EXPECT_NEAR(strong / weak, c(0.5) / c(0.9), 0.15 * c(0.5) / c(0.9));
}

// The random initial state (init.packing = "random"): no two grains within the gap, every
// grain clear of the walls and the base, the box filled at the declared fraction, seeded.
// (Its seed: tests/test_setup.cpp, with the lattice; its configuration key:
// tests/test_config.cpp.)
#include "setup/random_packing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

using namespace chuteflow;

namespace {
// Every pair at least r_i + r_j + gap apart (minimum image), every grain in the channel,
// half the gap clear of the side walls (unless periodic) and of the base's top `floor`.
void expect_clear(const core::Particles& p, const setup::PackingSpec& spec) {
    const core::Channel& ch = spec.channel;
    const double gap = setup::kRandomPackingGap * spec.diameter * (1.0 + spec.polydispersity);
    // Rounding: a margin far below the gap (0.05 D) and far above the doubles' 1e-16.
    const double eps = 1e-12;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        EXPECT_GE(p.x[i], 0.0);
        EXPECT_LT(p.x[i], ch.length);
        if (ch.periodic_y) {
            EXPECT_GE(p.y[i], 0.0);
            EXPECT_LT(p.y[i], ch.width);
        } else {
            EXPECT_GE(p.y[i] - r, 0.5 * gap - eps);
            EXPECT_LE(p.y[i] + r, ch.width - 0.5 * gap + eps);
        }
        EXPECT_GE(p.z[i] - r, spec.floor + 0.5 * gap - eps);
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
            ch.minimum_image(dx, dy);
            const double dz = p.z[i] - p.z[j];
            ASSERT_GE(std::sqrt(dx * dx + dy * dy + dz * dz), r + p.radius[j] + gap - eps)
                << "grains " << i << " and " << j;
        }
    }
}
} // namespace

TEST(RandomPacking, EveryGrainClearsTheOthersTheWallsAndTheBase) {
    // Polydisperse, over a bumpy base's floor, between walls.
    const setup::PackingSpec walls{{10.0, 12.0, false}, 1234, 1.0, 0.2, 0.5, 9, 1.0};
    const core::Particles p = setup::random_packing(walls);
    ASSERT_EQ(p.size(), 1234u);
    expect_clear(p, walls);
    double px = 0, py = 0, pz = 0, m = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_GE(p.radius[i], 0.4 - 1e-12);
        EXPECT_LE(p.radius[i], 0.6 + 1e-12);
        px += p.mass[i] * p.vx[i], py += p.mass[i] * p.vy[i], pz += p.mass[i] * p.vz[i];
        m += p.mass[i];
    }
    // Starts from rest: the mean is removed to rounding (velocities of order 0.7).
    EXPECT_NEAR(px / m, 0.0, 1e-12);
    EXPECT_NEAR(py / m, 0.0, 1e-12);
    EXPECT_NEAR(pz / m, 0.0, 1e-12);
    // A channel periodic across: the pairs across y = 0 count too.
    const setup::PackingSpec periodic{{6.0, 5.0, true}, 400, 1.0, 0.0, 0.1, 3};
    const core::Particles q = setup::random_packing(periodic);
    ASSERT_EQ(q.size(), 400u);
    expect_clear(q, periodic);
}

TEST(RandomPacking, FillsItsBoxAtTheDeclaredFractionUniformly) {
    // 3000 unit grains in 10 x 12: the box is 3000 (pi / 6) / (0.25 * 120) = 52.4 D high.
    const setup::PackingSpec spec{{10.0, 12.0, false}, 3000, 1.0, 0.0, 0.1, 5};
    const core::Particles p = setup::random_packing(spec);
    const double height = 3000 * std::numbers::pi / 6 / (setup::kRandomPackingFraction * 120.0);
    const double wall = 0.5 + 0.5 * setup::kRandomPackingGap;
    const double lo = wall, hi = height - wall;
    double top = 0, mean_z = 0, mean_y = 0, mean_x = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        top = std::max(top, p.z[i]);
        mean_z += p.z[i] / 3000, mean_y += p.y[i] / 3000, mean_x += p.x[i] / 3000;
    }
    // The highest of 3000 centres uniform over a span of ~51 D: within ~0.2 D of the top
    // (the chance that none of 3000 lies in the top 0.5 D is (1 - 0.5/51)^3000 ~ 1e-13).
    EXPECT_LE(top, hi + 1e-12);
    EXPECT_GE(top, hi - 0.5);
    // The walls and base cut the box symmetrically, so the centres' means are the box's
    // middle; 5 standard errors of a uniform variable (span / sqrt(12 N)).
    const auto tolerance = [](double span) { return 5.0 * span / std::sqrt(12.0 * 3000); };
    EXPECT_NEAR(mean_z, 0.5 * (lo + hi), tolerance(hi - lo));
    EXPECT_NEAR(mean_y, 6.0, tolerance(12.0 - 2 * wall));
    EXPECT_NEAR(mean_x, 5.0, tolerance(10.0));
    // The velocities: variance 0.1 per component, 9000 draws (relative standard error of a
    // variance sqrt(2 / 9000) = 1.5 %: 5 of them).
    double sum2 = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        sum2 += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    EXPECT_NEAR(sum2 / 9000, 0.1, 0.1 * 5 * std::sqrt(2.0 / 9000));
}

TEST(RandomPacking, AChannelNarrowerThanAGrainIsRefused) {
    EXPECT_THROW(setup::random_packing({{10.0, 1.02, false}, 10, 1.0, 0.0, 0.1, 1}),
                 std::invalid_argument);
}

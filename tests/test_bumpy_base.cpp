// The bumpy base: the glued monolayer (setup/glued_monolayer.*) and grains on it (the engine's
// base-grain contacts, checked against the reference stepper in test_reference_stepper.cpp).
#include "core/engine.hpp"
#include "fixtures.hpp"
#include "setup/glued_monolayer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

using namespace chuteflow;
using namespace chuteflow::testing;

namespace {
double largest_gap(const core::BaseGrains& base, const core::Channel& ch) {
    // The largest distance from a point of the base to its nearest glued centre, on a grid
    // of 0.05 D (away from the side walls, where centres stay r_b off).
    double worst = 0.0;
    for (double x = 0.0; x < ch.length; x += 0.05)
        for (double y = 1.0; y < ch.width - 1.0; y += 0.05) {
            double nearest = 1e9;
            for (std::size_t b = 0; b < base.x.size(); ++b) {
                double dx = x - base.x[b], dy = y - base.y[b];
                ch.minimum_image(dx, dy);
                nearest = std::min(nearest, std::hypot(dx, dy));
            }
            worst = std::max(worst, nearest);
        }
    return worst;
}
} // namespace

// Coverage 0.80, no two glued grains overlapping, centres clear of the side walls, and no
// hole a grain of the base's size could sink through to the plane: that needs a point at
// least r + r_b = 1 D from every glued centre.
TEST(BumpyBase, ARandomMonolayerCoversTheBaseWithoutOverlapsOrHoles) {
    const core::Channel ch{12.0, 10.0, false};
    const core::BaseGrains base = setup::random_monolayer(ch, 1.0, 7);
    const double coverage =
        static_cast<double>(base.x.size()) * std::numbers::pi * 0.25 / (ch.length * ch.width);
    EXPECT_NEAR(coverage, setup::kBaseCoverage, 0.01);
    double closest = 1e9;
    for (std::size_t a = 0; a < base.x.size(); ++a) {
        EXPECT_GE(base.y[a], 0.5 - 1e-12);
        EXPECT_LE(base.y[a], ch.width - 0.5 + 1e-12);
        for (std::size_t b = a + 1; b < base.x.size(); ++b) {
            double dx = base.x[a] - base.x[b], dy = base.y[a] - base.y[b];
            ch.minimum_image(dx, dy);
            closest = std::min(closest, std::hypot(dx, dy));
        }
    }
    EXPECT_GT(closest, 1.0 - 2e-6);
    const double gap = largest_gap(base, ch);
    std::cout << base.x.size() << " glued grains, closest pair " << closest
              << ", largest distance to a glued centre " << gap << "\n";
    EXPECT_LT(gap, 1.0);
    // A channel 2.5 d_b wide cannot hold that coverage in one layer (two rows at most): the
    // relaxation says so rather than leave disks overlapping.
    for (const bool periodic : {false, true})
        EXPECT_THROW(setup::random_monolayer({12.0, 2.5, periodic}, 1.0, 4), std::invalid_argument)
            << periodic;
    // Another seed, another base; the same seed, the same base.
    EXPECT_NE(setup::random_monolayer(ch, 1.0, 8).x, base.x);
    EXPECT_EQ(setup::random_monolayer(ch, 1.0, 7).x, base.x);
}

// A lone grain let go just above the base at 10 degrees: on the flat base it rolls away
// without slipping (dv/dt = 5/7 g sin theta, as test_incline.cpp checks); on the bumpy base
// it drops among the glued grains, rolls and hops from hole to hole (measured: 0.4 to 5.6 D,
// against the 400 D it rolls on the flat base in the same 80 time units) until a hole traps
// it: at rest, its speed decaying to rounding.
TEST(BumpyBase, ALoneGrainComesToRestOnItWhileItRollsAwayOnTheFlatBase) {
    for (const bool bumpy : {false, true}) {
        core::EngineParams params = paper_params();
        params.channel = {12.0, 10.0, false};
        params.gravity = incline_gravity(10.0);
        if (bumpy) params.base = setup::random_monolayer(params.channel, 1.0, 3);
        const double floor = bumpy ? 1.0 : 0.0;
        for (const double x0 : {2.0, 5.3, 8.7}) {
            core::Particles p;
            p.add(x0, 5.0 + 0.37 * x0, floor + 0.5 + (bumpy ? 0.05 : 1e-6), 0, 0, 0, 0, 0, 0, 1.0);
            core::Engine engine(params, p);
            const double t = 80.0;
            engine.advance(static_cast<std::uint64_t>(t / params.dt));
            const auto& q = engine.particles();
            const double speed = std::hypot(q.vx[0], q.vy[0], q.vz[0]);
            if (bumpy) {
                double moved = q.x[0] - x0, across = 0.0;
                params.channel.minimum_image(moved, across);
                std::cout << "bumpy base, grain from x = " << x0 << ": speed " << speed << " after "
                          << t << ", moved " << moved << "\n";
                EXPECT_LT(speed, 1e-6) << x0;
                EXPECT_LT(std::abs(moved), 10.0) << x0;
                EXPECT_GT(q.z[0], 1.0); // resting on glued grains, not on the plane
            } else {
                const double expected = 5.0 / 7.0 * std::sin(10.0 * std::numbers::pi / 180.0) * t;
                EXPECT_NEAR(q.vx[0], expected, 0.01 * expected) << x0;
            }
        }
    }
}

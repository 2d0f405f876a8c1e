// Rolling resistance (core/rolling_resistance.hpp) on whole grains: a sphere rolling on a flat
// base decelerates at (5/7) mu_r g, rolls down an incline at (5/7) g (sin theta - mu_r cos
// theta), stays put where tan theta < mu_r, and a bed of grains stays at rest to steeper
// angles with it (its angle of repose grows).
//
// Rolling without slip with a couple of magnitude mu_r r F_n against the rolling: m a = F_t,
// I dw/dt = -r F_t - mu_r r F_n (for v = w r, I = m r^2 2/5), so a = -(mu_r g cos theta) /
// (1 + 2/5) on top of the incline's (5/7) g sin theta. The spring of the couple is stretched
// to its cap within mu_r F_n / (k_t v) ~ 2e-6 time units of rolling, and the tangential
// spring rings with a slip velocity below 1e-3 (tests/test_incline.cpp), against speed
// changes of 0.1-0.3 over the measured intervals: the accelerations are checked to 1 %.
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

constexpr double kDegree = std::numbers::pi / 180.0;

core::EngineParams one_sphere_params(double angle_deg, double rolling_friction, bool hertz) {
    core::EngineParams params = paper_params();
    params.channel.periodic_y = true;
    params.gravity = incline_gravity(angle_deg);
    params.boundary_contact.rolling_friction = rolling_friction;
    if (hertz) {
        for (core::ContactMaterial* m : {&params.grain_contact, &params.boundary_contact}) {
            m->law = core::ContactLawKind::hertz;
            m->youngs_modulus = 1e7;
            m->poisson_ratio = 0.3;
        }
        params.dt =
            core::shortest_contact_time(params.grain_contact, params.boundary_contact, 1.0, 0.5) /
            core::kAutoStepsPerContact;
    }
    return params;
}

struct Rolled {
    double v0, v1, w1; // v_x at t0 and t1, spin w_y at t1
};

// A unit sphere on the base, its weight on it, rolling at v (w = v / r): its velocity at t0 and
// t1 and its spin at t1.
Rolled roll(const core::EngineParams& params, double v, double t0, double t1) {
    const double r = 0.5, cos_t = -params.gravity.z;
    core::Particles p;
    // Resting at its equilibrium overlap (linear law: F_n = k_n delta; the Hertz grain settles
    // from there within a few contact times).
    p.add(1.0, 5.0, r - cos_t / params.boundary_contact.stiffness, v, 0, 0, 0, v / r, 0, 1.0);
    core::Engine engine(params, p);
    const auto steps = [&](double t) {
        return static_cast<std::uint64_t>(std::llround(t / params.dt));
    };
    engine.advance(steps(t0));
    const double v0 = engine.particles().vx[0];
    engine.advance(steps(t1) - steps(t0));
    return {v0, engine.particles().vx[0], engine.particles().wy[0]};
}

} // namespace

TEST(RollingResistance, ASphereRollingOnAFlatBaseDeceleratesAtFiveSeventhsMuRG) {
    for (const bool hertz : {false, true}) {
        const double mu_r = 0.1, t0 = 1.0, t1 = 5.0;
        const Rolled m = roll(one_sphere_params(0.0, mu_r, hertz), 1.0, t0, t1);
        const double a = (m.v1 - m.v0) / (t1 - t0), expected = -5.0 / 7.0 * mu_r;
        std::cout << (hertz ? "hertz" : "linear") << ": deceleration " << a << ", -(5/7) mu_r g "
                  << expected << "\n";
        EXPECT_NEAR(a, expected, 0.01 * std::abs(expected));
        EXPECT_NEAR(m.w1 * 0.5, m.v1, 1e-3); // still rolling without slip
    }
    // Without the couple it keeps its speed (the same sphere, the plain law).
    const Rolled free = roll(one_sphere_params(0.0, 0.0, false), 1.0, 1.0, 5.0);
    EXPECT_NEAR(free.v1, free.v0, 1e-4);
}

TEST(RollingResistance, ASphereRollsDownAtFiveSeventhsOfGSinThetaLessMuRGCosTheta) {
    const double theta = 20.0, mu_r = 0.1, t0 = 0.5, t1 = 2.0;
    const Rolled m = roll(one_sphere_params(theta, mu_r, false), 0.0, t0, t1);
    const double a = (m.v1 - m.v0) / (t1 - t0);
    const double expected =
        5.0 / 7.0 * (std::sin(theta * kDegree) - mu_r * std::cos(theta * kDegree));
    std::cout << "down the incline: a " << a << ", (5/7) g (sin - mu_r cos) " << expected << "\n";
    EXPECT_NEAR(a, expected, 0.01 * expected);
}

// Below tan theta = mu_r the couple holds the sphere: it stays put (rocking on its springs),
// where without the couple it rolls away at (5/7) g sin theta.
TEST(RollingResistance, ASphereStaysOnAnInclineFlatterThanItsRollingFriction) {
    const double theta = 4.0, mu_r = 0.1; // tan 4 deg = 0.070
    const Rolled held = roll(one_sphere_params(theta, mu_r, false), 0.0, 0.0, 2.0);
    std::cout << "on a 4 degree incline with mu_r 0.1: v after 2 = " << held.v1 << "\n";
    EXPECT_LT(std::abs(held.v1), 1e-3);
    const Rolled rolls = roll(one_sphere_params(theta, 0.0, false), 0.0, 0.0, 2.0);
    EXPECT_NEAR(rolls.v1, 2.0 * 5.0 / 7.0 * std::sin(theta * kDegree), 0.01 * rolls.v1);
}

namespace {

// The angle of repose as the angle of stability of a bed: 4 layers of grains (200, on a 10 x 5
// bumpy base, periodic in x and y) settled for 10 time units on the level base, then tilted 1
// degree at a time, 1 time unit at each angle, until the bed flows (its mean v_x past 0.2
// sqrt(gD): a bed at rest creeps at 1e-4, a flowing one gains ~0.3 a time unit at the first
// angles past its stability). The tilt goes through the engine's state (a new engine of the
// next angle continuing the last one's, histories kept). Softer grains (k_n = 2e4) for a
// longer step: the angle does not depend on the stiffness once overlaps are small (here
// below 0.1 %).
double stability_angle(double rolling_friction) {
    core::EngineParams params = paper_params();
    params.channel = {10.0, 5.0, true};
    for (core::ContactMaterial* m : {&params.grain_contact, &params.boundary_contact}) {
        m->stiffness = 2e4;
        m->rolling_friction = rolling_friction;
    }
    params.dt =
        core::shortest_contact_time(params.grain_contact, params.boundary_contact, 1.0, 0.5) /
        core::kAutoStepsPerContact;
    params.base = setup::random_monolayer(params.channel, 1.0, 3);
    core::Particles p;
    for (int k = 0; k < 4; ++k)
        for (int a = 0; a < 10; ++a)
            for (int b = 0; b < 5; ++b)
                p.add(0.5 + a, 0.5 + b, 1.6 + 1.05 * k, 0, 0, 0, 0, 0, 0, 1.0);
    const auto steps = static_cast<std::uint64_t>(1.0 / params.dt);
    params.gravity = incline_gravity(0.0);
    core::Engine settled(params, p);
    settled.advance(10 * steps);
    core::EngineState state = settled.state();
    for (int angle = 1; angle <= 60; ++angle) {
        params.gravity = incline_gravity(angle);
        core::Engine tilted(params, std::move(state));
        tilted.advance(steps);
        const core::Particles& g = tilted.particles();
        double vx = 0.0;
        for (std::size_t i = 0; i < g.size(); ++i) vx += g.vx[i] / static_cast<double>(g.size());
        if (vx > 0.2) return angle;
        state = tilted.state();
    }
    return 90.0;
}

} // namespace

TEST(RollingResistance, ABedStaysAtRestToSteeperAnglesWithRollingFriction) {
    // Measured: 25 degrees without, 26, 28 and 30 with mu_r = 0.05, 0.1 and 0.2.
    const double plain = stability_angle(0.0), resisted = stability_angle(0.2);
    std::cout << "angle of stability: " << plain << " deg without rolling friction, " << resisted
              << " deg with mu_r = 0.2\n";
    EXPECT_GE(plain, 15.0); // frictional spheres on a bumpy base: no flow on a gentle slope
    EXPECT_GE(resisted, plain + 3.0);
}

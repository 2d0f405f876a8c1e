// A single sphere on the inclined base: rolling without slip (a = 5/7 g sin theta) when
// tan theta < 7/2 mu, sliding (a = g (sin theta - mu cos theta)) above.
//
// The grain starts at rest at its equilibrium overlap, its tangential spring unstretched;
// the spring then rings at sqrt(3.5 k_t / m) ~ 450 rad/time with a slip-velocity amplitude
// below 1e-3, against a speed of ~0.5 after two time units: accelerations are checked to
// 0.5 %.
#include "core/engine.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

using namespace chuteflow;
using namespace chuteflow::testing;

namespace {
struct Motion {
    double vx, wy;
};

Motion roll_down(double angle_deg, double wall_friction, double duration) {
    auto params = paper_params();
    params.channel.periodic_y = true;
    params.boundary_contact.friction = wall_friction;
    params.gravity = incline_gravity(angle_deg);
    const double cos_t = -params.gravity.z;
    core::Particles p;
    p.add(1.0, 5.0, 0.5 - cos_t / params.boundary_contact.stiffness, 0, 0, 0, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    engine.advance(static_cast<std::uint64_t>(std::llround(duration / params.dt)));
    return {engine.particles().vx[0], engine.particles().wy[0]};
}
} // namespace

TEST(Incline, SphereRollsWithFiveSeventhsOfGSinTheta) {
    const double theta = 20.0, T = 2.0;
    const Motion m = roll_down(theta, 0.596, T);
    const double a = 5.0 / 7.0 * std::sin(theta * std::numbers::pi / 180);
    EXPECT_NEAR(m.vx / T, a, 5e-3 * a);
    std::cout << "rolling: a measured " << m.vx / T << ", 5/7 g sin theta = " << a << "\n";
    // Rolling without slip: v = omega r, up to the ringing of the undamped tangential
    // spring, started unstretched: slip amplitude F_t sqrt(3.5 / k_t) with F_t = 2/7 sin theta
    // (the 3.5 = 1 + m r^2 / I couples translation and spin).
    const double ft = 2.0 / 7.0 * std::sin(theta * std::numbers::pi / 180);
    const double ringing = ft * std::sqrt(3.5 / (2.0 / 7.0 * 2e5));
    EXPECT_LT(std::abs(m.wy * 0.5 - m.vx), 1.05 * ringing);
}

TEST(Incline, SphereSlidesWhenFrictionCannotHoldTheRoll) {
    const double theta = 30.0, mu = 0.1, T = 2.0;
    const Motion m = roll_down(theta, mu, T);
    const double t = theta * std::numbers::pi / 180;
    const double a = std::sin(t) - mu * std::cos(t);
    EXPECT_NEAR(m.vx / T, a, 5e-3 * a);
    std::cout << "sliding: a measured " << m.vx / T << ", g (sin - mu cos) = " << a << "\n";
    // The friction torque r mu m g cos theta spins it up at 5 mu g cos theta / d.
    const double alpha = 5.0 * mu * std::cos(t);
    EXPECT_NEAR(m.wy / T, alpha, 5e-3 * alpha);
    EXPECT_GT(m.vx - 0.5 * m.wy, 0.1); // still slipping
}

TEST(Incline, SphereStaysAtRestOnAFlatBase) {
    const Motion m = roll_down(0.0, 0.596, 1.0);
    EXPECT_NEAR(m.vx, 0.0, 1e-12);
    EXPECT_NEAR(m.wy, 0.0, 1e-12);
}

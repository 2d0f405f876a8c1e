// Binary collisions through the whole engine, against the linear spring-dashpot solution.
//
// Tolerances: the automatic step resolves a contact with 50 steps. Velocity Verlet's own
// error on the rebound is second order, (omega dt)^2/24 ((pi/50)^2/24 ~ 2e-4 at 50 steps);
// the dashpot, which sees the half-step velocity, lags by dt/2 and adds a first-order error
// ~ zeta omega dt (zeta the damping ratio): 6e-4 for e = 0.972, 5e-3 for e = 0.8, 1.4e-2 for
// e = 0.5. Restitution is checked to e ((omega dt)^2/24 + zeta omega dt), omega =
// sqrt(k_n / m_eff). Contact durations (steps with a non-zero force) are read off whole
// steps: +-1.5 dt.
#include "core/engine.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

using namespace chuteflow;
using namespace chuteflow::testing;

namespace {

class Recorder : public core::Observer {
public:
    explicit Recorder(std::function<void(const core::StepView&)> f) : f_(std::move(f)) {}
    void on_step(const core::StepView& v) override { f_(v); }

private:
    std::function<void(const core::StepView&)> f_;
};

struct Collision {
    double restitution;
    double duration;
};

// Two grains approaching along x at relative speed 1, far from all walls.
Collision grain_grain(const core::EngineParams& params, double dx0 = 1.05) {
    core::Particles p;
    p.add(10.0 - 0.5 * dx0, 10.0, 5.0, 0.5, 0, 0, 0, 0, 0, 1.0);
    p.add(10.0 + 0.5 * dx0, 10.0, 5.0, -0.5, 0, 0, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    std::uint64_t contact_steps = 0;
    double last_v = 0.5;
    Recorder rec([&](const core::StepView& v) {
        const double vx = v.particles.vx[index_of(v.particles, 0)];
        if (vx != last_v) ++contact_steps; // a force acted during this step
        last_v = vx;
    });
    core::Observer* obs[] = {&rec};
    engine.advance(static_cast<std::uint64_t>(0.2 / params.dt), obs);
    const auto& q = engine.particles();
    const std::size_t a = index_of(q, 0), b = index_of(q, 1);
    return {(q.vx[b] - q.vx[a]) / 1.0, contact_steps * params.dt};
}

// One grain falling onto the base at speed 1.
Collision grain_wall(const core::EngineParams& params) {
    core::Particles p;
    p.add(10.0, 10.0, 0.55, 0, 0, -1.0, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    std::uint64_t contact_steps = 0;
    Recorder rec([&](const core::StepView& v) {
        if (v.step_boundary_forces.base.z != 0.0) ++contact_steps;
    });
    core::Observer* obs[] = {&rec};
    engine.advance(static_cast<std::uint64_t>(0.2 / params.dt), obs);
    return {engine.particles().vz[0], contact_steps * params.dt};
}

double restitution_tolerance(double e, double dt, double kn, double m_eff) {
    const double zeta = core::LinearSpringDashpot::damping_ratio(e);
    const double omega_dt = std::sqrt(kn / m_eff) * dt;
    return e * (omega_dt * omega_dt / 24.0 + zeta * omega_dt);
}

} // namespace

TEST(BinaryCollision, GrainGrainReboundsWithTheClampedRestitution) {
    const auto params = paper_params();
    const Collision c = grain_grain(params);
    const double expected = core::LinearSpringDashpot::clamped_restitution(0.972);
    EXPECT_NEAR(c.restitution, expected, restitution_tolerance(0.972, params.dt, 2e5, 0.5));
    const double tc = core::LinearSpringDashpot::clamped_contact_time(2e5, 0.972, 0.5);
    std::cout << "grain-grain: e measured " << c.restitution << ", formula " << expected
              << "; contact " << c.duration << ", formula " << tc << "\n";
    EXPECT_NEAR(c.duration, tc, 1.5 * params.dt);
}

TEST(BinaryCollision, GrainWallReboundsWithTheWallRestitution) {
    const auto params = paper_params();
    const Collision c = grain_wall(params);
    const double expected = core::LinearSpringDashpot::clamped_restitution(0.8);
    EXPECT_NEAR(c.restitution, expected, restitution_tolerance(0.8, params.dt, 2e5, 1.0));
    const double tc = core::LinearSpringDashpot::clamped_contact_time(2e5, 0.8, 1.0);
    std::cout << "grain-wall: e measured " << c.restitution << ", formula " << expected
              << "; contact " << c.duration << ", formula " << tc << "\n";
    EXPECT_NEAR(c.duration, tc, 1.5 * params.dt);
}

TEST(BinaryCollision, RestitutionHoldsAcrossStiffnessAndElasticity) {
    for (double e : {0.5, 0.9, 1.0}) {
        auto params = paper_params();
        params.grain_contact = material(e, 0.33, 5e4);
        params.dt = core::LinearSpringDashpot::contact_time(5e4, e, 0.5) / 50;
        EXPECT_NEAR(grain_grain(params).restitution,
                    core::LinearSpringDashpot::clamped_restitution(e),
                    restitution_tolerance(e, params.dt, 5e4, 0.5))
            << "e = " << e;
    }
}

TEST(BinaryCollision, ContactTimeScalesAsInverseSquareRootOfStiffness) {
    auto params = paper_params();
    params.grain_contact.stiffness = 5e4;
    const double soft = grain_grain(params).duration;
    params.grain_contact.stiffness = 2e5;
    const double stiff = grain_grain(params).duration;
    EXPECT_NEAR(soft / stiff, 2.0, 0.08); // durations known to +-1.5 dt of ~50 dt
}

// Oblique impact on the base at a glancing angle: the grain slides throughout the contact,
// so the tangential impulse is mu times the normal one (Coulomb), and the spin gained is
// the torque impulse r J_t / I = 5 J_t / (m d).
TEST(ObliqueImpact, SlidingImpactFollowsCoulombAndGainsTheMatchingSpin) {
    const auto params = paper_params();
    core::Particles p;
    const double vt = 10.0, vn = 1.0;
    p.add(10.0, 10.0, 0.55, vt, 0, -vn, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    engine.advance(static_cast<std::uint64_t>(0.2 / params.dt));
    const auto& q = engine.particles();
    const double jn = q.vz[0] + vn; // normal impulse per unit mass
    const double jt = vt - q.vx[0]; // tangential impulse per unit mass (against the slide)
    // The tangential spring needs ~1 % of the contact to reach the Coulomb limit.
    EXPECT_NEAR(jt / jn, 0.596, 0.02 * 0.596);
    std::cout << "oblique sliding impact: J_t / J_n = " << jt / jn << " (mu_m = 0.596), spin "
              << q.wy[0] << " = 5 J_t / (m d) " << 5.0 * jt << "\n";
    EXPECT_NEAR(q.wy[0], 5.0 * jt / 1.0, 1e-9 * q.wy[0]);
    EXPECT_GT(q.wy[0], 0.0); // rolls forward: top moves downstream
    EXPECT_EQ(q.vy[0], 0.0);
}

// A slow oblique impact sticks: the contact point ends with (almost) no slip relative to
// what pure sliding would have left.
TEST(ObliqueImpact, SlowTangentialImpactIsNotCoulombLimited) {
    const auto params = paper_params();
    core::Particles p;
    const double vt = 0.5, vn = 1.0;
    p.add(10.0, 10.0, 0.55, vt, 0, -vn, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    engine.advance(static_cast<std::uint64_t>(0.2 / params.dt));
    const auto& q = engine.particles();
    const double jn = q.vz[0] + vn, jt = vt - q.vx[0];
    EXPECT_LT(jt / jn, 0.596 * 0.999); // below the Coulomb bound: sticking part of the time
    EXPECT_NEAR(q.wy[0], 5.0 * jt, 1e-9 * std::abs(q.wy[0]));
}

// Coarser steps than the automatic 50 a contact (run.steps_per_contact), 25 and 12.5 (docs/
// validation.md's dt check at (33, 5)): the rebound still within the error model's bound,
// which grows with the step (measured: e_g 0.97199 and 0.97115 against 0.97216, e_m 0.8062
// and 0.8019 against 0.8081).
TEST(BinaryCollision, CoarserStepsKeepTheRestitutionWithinTheErrorModel) {
    for (double steps : {25.0, 12.5}) {
        auto params = paper_params();
        params.dt *= core::kAutoStepsPerContact / steps;
        EXPECT_NEAR(grain_grain(params).restitution,
                    core::LinearSpringDashpot::clamped_restitution(0.972),
                    restitution_tolerance(0.972, params.dt, 2e5, 0.5))
            << steps << " steps";
        EXPECT_NEAR(grain_wall(params).restitution,
                    core::LinearSpringDashpot::clamped_restitution(0.8),
                    restitution_tolerance(0.8, params.dt, 2e5, 1.0))
            << steps << " steps";
    }
}

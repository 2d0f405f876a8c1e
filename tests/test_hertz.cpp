// The Hertz-Mindlin law (core/hertz_mindlin.hpp), alone and through the whole engine:
// restitution independent of the impact speed, the Hertz contact time, Mindlin's tangential
// stiffness, the automatic time step.
//
// Tolerances. The law's alpha(e) comes from an RK4 integration of the dimensionless
// collision (e to ~2e-8, see hertz_mindlin.cpp): inverting it back is exact to the
// bisection's 1e-12. Through the engine (velocity Verlet, dt = t_c(20 sqrt(gD)) / 50, so 50 to 95
// steps per contact at 20 down to 0.1 sqrt(gD)) the dashpot sees the half-step velocity:
// as for the linear law (test_collisions.cpp) that costs e (2e-4 + zeta omega dt), with the
// equivalent damping ratio zeta = alpha / 2 (0.0083 for e = 0.972, 0.068 for 0.8) and
// omega dt <= pi / 50: 7e-4 and 3.6e-3, checked to 1e-3 and 5e-3 (measured: within 1.4e-4
// and 9e-4 from 0.1 to 20 sqrt(gD)).
#include "core/engine.hpp"
#include "core/hertz_mindlin.hpp"
#include "core/time_step.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace chuteflow;
using namespace chuteflow::testing;

namespace {

core::ContactMaterial hertz(double e, double mu) {
    core::ContactMaterial m{0.0, 0.0, e, mu, 0.0};
    m.law = core::ContactLawKind::hertz;
    m.youngs_modulus = 1e7;
    m.poisson_ratio = 0.3;
    return m;
}

core::EngineParams hertz_params(double e_grain = 0.972, double e_wall = 0.8) {
    core::EngineParams p = paper_params();
    p.grain_contact = hertz(e_grain, 0.33);
    p.boundary_contact = hertz(e_wall, 0.596);
    p.dt = core::shortest_contact_time(p.grain_contact, p.boundary_contact, 1.0, 0.5) /
           core::kAutoStepsPerContact;
    return p;
}

class ContactSteps : public core::Observer {
public:
    explicit ContactSteps(bool wall) : wall_(wall) {}
    void on_step(const core::StepView& v) override {
        const bool touching =
            wall_ ? v.step_boundary_forces.base.z != 0.0 : v.particles.vx[0] != last_vx_;
        last_vx_ = v.particles.vx[0];
        if (touching) ++steps;
    }
    std::uint64_t steps = 0;

private:
    bool wall_;
    double last_vx_ = 0.0;
};

struct Collision {
    double restitution, duration;
};

// Two unit grains meeting head-on at relative speed v (or, with `wall`, one grain falling
// onto the base at v), far from everything else.
Collision collide(const core::EngineParams& params, double v, bool wall) {
    core::Particles p;
    const double gap = 0.02;
    if (wall) {
        p.add(10.0, 10.0, 0.5 + gap, 0, 0, -v, 0, 0, 0, 1.0);
    } else {
        p.add(10.0 - 0.5 - 0.5 * gap, 10.0, 5.0, 0.5 * v, 0, 0, 0, 0, 0, 1.0);
        p.add(10.0 + 0.5 + 0.5 * gap, 10.0, 5.0, -0.5 * v, 0, 0, 0, 0, 0, 1.0);
    }
    core::Engine engine(params, p);
    ContactSteps watch(wall);
    core::Observer* obs[] = {&watch};
    const double t = gap / v + 5.0 * core::HertzMindlin::contact_time(5e6, 0.25, 0.5, v);
    engine.advance(static_cast<std::uint64_t>(t / params.dt) + 10, obs);
    const auto& q = engine.particles();
    const double e = wall ? q.vz[0] / v : (q.vx[index_of(q, 1)] - q.vx[index_of(q, 0)]) / v;
    return {e, static_cast<double>(watch.steps) * params.dt};
}

} // namespace

TEST(HertzLaw, DampingCoefficientGivesTheRequestedRestitution) {
    EXPECT_NEAR(core::HertzMindlin::restitution(0.0), 1.0, 1e-7); // elastic: no loss
    double previous = 1.0;
    for (double e : {0.99, 0.972, 0.9, 0.8, 0.5, 0.2}) {
        const double alpha = core::HertzMindlin::damping_coefficient(e);
        EXPECT_NEAR(core::HertzMindlin::restitution(alpha), e, 1e-9) << e;
        EXPECT_GT(alpha, 0.0);
        EXPECT_LT(core::HertzMindlin::restitution(alpha), previous); // more damping, less e
        previous = e;
    }
}

TEST(HertzLaw, StaticOverlapGivesTheHertzForceAndMindlinStiffness) {
    const core::HertzMindlin law(hertz(0.972, 0.33), 1e-4);
    const double e_star = 1e7 / (2.0 * (1.0 - 0.09));
    core::LawHistory<core::HertzMindlin> shear{};
    const double d = 1e-3, r_star = 0.25;
    const core::ContactLoad c = law.apply({{0, 0, 1}, d, {0, 0, 0}, 0.5, r_star, {}}, shear);
    EXPECT_NEAR(c.normal_force, 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(d, 1.5),
                1e-12 * c.normal_force);
    // A tiny slip (no Coulomb cap): F_t = -k_t xi, k_t = 2 (1 - nu) / (2 - nu) 2 E* sqrt(R* d).
    core::LawHistory<core::HertzMindlin> slip{};
    const core::ContactLoad t = law.apply({{0, 0, 1}, d, {1e-3, 0, 0}, 0.5, r_star, {}}, slip);
    const double kt = 2.0 * 0.7 / 1.7 * 2.0 * e_star * std::sqrt(r_star * d);
    EXPECT_NEAR(t.force.x, -kt * 1e-3 * 1e-4, 1e-9 * kt * 1e-7);
}

TEST(HertzCollision, RestitutionIsTheSameAtEveryImpactSpeed) {
    const core::EngineParams params = hertz_params();
    for (double v : {0.1, 1.0, 5.0, 20.0}) {
        const Collision g = collide(params, v, false), w = collide(params, v, true);
        std::cout << "hertz, impact at " << v << ": grain-grain e " << g.restitution
                  << " (0.972), grain-wall e " << w.restitution << " (0.8)\n";
        EXPECT_NEAR(g.restitution, 0.972, 1e-3) << v;
        EXPECT_NEAR(w.restitution, 0.8, 5e-3) << v;
    }
}

// Elastic (e = 1), so that the duration is Hertz's: 2.868 (m*^2 / (R* E*^2 v))^(1/5) (the
// law's closed form, checked against the textbook's 2.87 to its rounding), read off whole
// steps at dt = t_c / 400: a step counts when a force acted at either of its ends, so up
// to 2 more than the contact holds (+-2.5 dt).
TEST(HertzCollision, ContactTimeIsHertzs) {
    for (double v : {0.5, 10.0}) {
        core::EngineParams params = hertz_params(1.0, 1.0);
        const double e_star = 1e7 / (2.0 * (1.0 - 0.09)), m = 0.5, r = 0.25;
        const double textbook = 2.87 * std::pow(m * m / (r * e_star * e_star * v), 0.2);
        const double exact = core::HertzMindlin::contact_time(e_star, r, m, v);
        EXPECT_NEAR(exact, textbook, 1e-3 * textbook); // 2.87 is 2.868 rounded
        params.dt = exact / 400.0;
        const Collision c = collide(params, v, false);
        std::cout << "hertz, elastic impact at " << v << ": contact " << c.duration << ", Hertz "
                  << exact << " (2.87 (m*^2 / (R* E*^2 v))^(1/5) = " << textbook << ")\n";
        EXPECT_NEAR(c.duration, exact, 2.5 * params.dt) << v;
        EXPECT_NEAR(c.restitution, 1.0, 1e-4) << v;
    }
}

TEST(HertzTimeStep, AutomaticStepResolvesTheContactAtTheReferenceSpeed) {
    const core::EngineParams params = hertz_params();
    const double e_star = 1e7 / (2.0 * (1.0 - 0.09));
    // The grain pair (m* = 1/2, R* = 1/4) is shorter than a grain on the wall (1, 1/2).
    EXPECT_NEAR(params.dt * core::kAutoStepsPerContact,
                core::HertzMindlin::contact_time(e_star, 0.25, 0.5, core::kHertzImpactSpeed),
                1e-12);
    // An impact ten times faster than the reference still takes > 30 steps.
    EXPECT_GT(collide(params, 10.0 * core::kHertzImpactSpeed, false).duration / params.dt, 30.0);
}

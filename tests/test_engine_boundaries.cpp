// Periodic wrap, impenetrable walls, faults, determinism of the engine.
#include "core/engine.hpp"
#include "fixtures.hpp"
#include "setup/lattice_packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace chuteflow;
using namespace chuteflow::testing;

TEST(Periodic, GrainLeavingAtXEqualsLReentersAtZero) {
    auto params = paper_params();
    core::Particles p;
    p.add(19.9, 10.0, 5.0, 2.0, 0, 0, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    engine.advance(static_cast<std::uint64_t>(2.5 / params.dt));
    // Positions are wrapped at neighbour-list rebuilds, at the latest once the grains have
    // drifted kMaxCommonDisplacement together.
    const double x = engine.particles().x[0];
    EXPECT_NEAR(std::fmod(x + 20.0, 20.0), std::fmod(19.9 + 2.0 * engine.time(), 20.0), 1e-9);
    EXPECT_LT(x, 20.0 + core::Engine::kMaxCommonDisplacement + params.skin);
    EXPECT_GT(x, -params.skin);
    EXPECT_GE(engine.rebuilds(), 2u);
}

TEST(Periodic, CollisionAcrossTheBoundaryEqualsOneInside) {
    auto params = paper_params();
    auto collide = [&](double x_left) {
        core::Particles p;
        p.add(x_left, 10.0, 5.0, 0.5, 0, 0, 0, 0, 0, 1.0);
        p.add(x_left + 1.05, 10.0, 5.0, -0.5, 0, 0, 0, 0, 0, 1.0);
        for (double& x : p.x) x = std::fmod(x + 20.0, 20.0);
        core::Engine engine(params, p);
        engine.advance(static_cast<std::uint64_t>(0.2 / params.dt));
        const auto& q = engine.particles();
        return q.vx[index_of(q, 1)] - q.vx[index_of(q, 0)];
    };
    const double inside = collide(9.0), across = collide(19.5);
    EXPECT_GT(inside, 0.9);
    EXPECT_NEAR(across, inside, 1e-9);
}

TEST(Periodic, PeriodicYReplacesTheSideWalls) {
    auto params = paper_params();
    params.channel.periodic_y = true;
    core::Particles p;
    p.add(10.0, 19.9, 5.0, 0, 3.0, 0, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    engine.advance(static_cast<std::uint64_t>(1.0 / params.dt));
    EXPECT_NEAR(engine.particles().vy[0], 3.0, 1e-12); // never touched a wall
    EXPECT_EQ(engine.boundary_forces().walls().y, 0.0);
}

TEST(Walls, FastGrainsDoNotPenetrateBaseOrSideWalls) {
    auto params = paper_params();
    params.gravity = {0, 0, -1};
    core::Particles p;
    p.add(5.0, 1.0, 3.0, 0.0, -20.0, 0, 0, 0, 0, 1.0);   // into the wall at y = 0
    p.add(5.0, 19.0, 3.0, 0.0, 20.0, 0, 0, 0, 0, 1.0);   // into the wall at y = W
    p.add(12.0, 10.0, 1.0, 0.0, 0.0, -20, 0, 0, 0, 1.0); // into the base
    core::Engine engine(params, p);
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {
        engine.advance(1);
        worst = std::max(worst, engine.max_overlap_fraction());
        for (std::size_t i = 0; i < 3; ++i) {
            const auto& q = engine.particles();
            EXPECT_GT(q.y[i], 0.5 - 0.1);
            EXPECT_LT(q.y[i], 19.5 + 0.1);
            EXPECT_GT(q.z[i], 0.5 - 0.1);
        }
    }
    // Damped linear spring against an immovable wall (m_eff = m): the deepest overlap is
    // (v / omega_0) exp(-zeta/s atan(s/zeta)), s = sqrt(1 - zeta^2); ~0.040 D at v = 20.
    const double zeta = core::LinearSpringDashpot::damping_ratio(0.8),
                 s = std::sqrt(1 - zeta * zeta);
    const double deepest = 20.0 / std::sqrt(2e5) * std::exp(-zeta / s * std::atan(s / zeta));
    EXPECT_NEAR(worst, deepest, 0.01 * deepest); // the base impact is at 20.03 (gravity)
    const auto& q = engine.particles();
    EXPECT_GT(q.vy[index_of(q, 0)], 0.0);
    EXPECT_LT(q.vy[index_of(q, 1)], 0.0);
    EXPECT_GT(q.vz[index_of(q, 2)], 0.0);
}

TEST(Faults, OverlapPastTheBoundStopsTheRunWithAMessage) {
    auto params = paper_params();
    params.grain_contact.stiffness = params.boundary_contact.stiffness = 500.0; // far too soft
    core::Particles p;
    p.add(10.0, 10.0, 0.6, 0, 0, -20.0, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    try {
        engine.advance(static_cast<std::uint64_t>(0.1 / params.dt));
        FAIL() << "no fault raised";
    } catch (const core::SimulationFault& e) {
        // The physics, in words: the configuration's keys are the application's to name.
        EXPECT_NE(std::string(e.what()).find("too soft"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find("contact."), std::string::npos) << e.what();
    }
}

TEST(Faults, NonFiniteStateIsReported) {
    auto params = paper_params();
    core::Particles p;
    p.add(10.0, 10.0, 5.0, std::nan(""), 0, 0, 0, 0, 0, 1.0);
    EXPECT_THROW(
        {
            core::Engine engine(params, p);
            engine.advance(10);
        },
        core::SimulationFault);
}

namespace {
core::Engine dense_flow(int threads) {
    auto params = paper_params();
    params.channel = {10.0, 10.0, false};
    params.gravity = incline_gravity(30.0);
    params.threads = threads;
    setup::PackingSpec spec{params.channel, 800, 1.0, 0.1, 0.1, 11};
    return core::Engine(params, setup::lattice_packing(spec));
}
} // namespace

TEST(Determinism, SameThreadCountGivesBitwiseIdenticalRuns) {
    core::Engine a = dense_flow(2), b = dense_flow(2);
    a.advance(4000);
    b.advance(4000);
    EXPECT_EQ(a.particles().x, b.particles().x);
    EXPECT_EQ(a.particles().vz, b.particles().vz);
    EXPECT_EQ(a.particles().wy, b.particles().wy);
}

TEST(Determinism, OneAndTwoThreadsAgreeToRoundingOverAShortRun) {
    core::Engine a = dense_flow(1), b = dense_flow(2);
    // One time unit: the lower layers of the lattice have collapsed onto the base (many
    // contacts, shared between the threads' halves) but chaos has not yet amplified
    // rounding differences (~1e-16) past 1e-9.
    a.advance(10000);
    b.advance(10000);
    const auto& p = a.particles();
    const auto& q = b.particles();
    ASSERT_EQ(p.id, q.id);
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        worst = std::max({worst, std::abs(p.x[i] - q.x[i]), std::abs(p.z[i] - q.z[i]),
                          std::abs(p.vx[i] - q.vx[i])});
    EXPECT_LT(worst, 1e-9) << worst;
    EXPECT_GT(a.neighbor_pairs(), 500u);
    EXPECT_GT(a.max_overlap_fraction(), 0.0);
}

namespace {
// Records the grains' velocities at the steps it asks for.
class EveryNth : public core::Observer {
public:
    explicit EveryNth(std::uint64_t n) : n_(n) {}
    bool reads_grains(std::uint64_t step) const override { return step % n_ == 0; }
    void on_step(const core::StepView& v) override {
        if (v.step % n_ == 0) seen.push_back({v.step, v.particles.vx, v.particles.wy});
    }
    struct Seen {
        std::uint64_t step;
        core::GrainVector<double> vx, wy;
    };
    std::vector<Seen> seen;

private:
    std::uint64_t n_;
};
} // namespace

// Between the steps nobody looks at, the engine does a step's second half kick together
// with the next step's first kick and drift, chunk by chunk inside the contact pass (chunks
// other threads' rows reach after the barrier): the trajectory must be bitwise that of steps
// taken one at a time (each of which ends on whole-step velocities), and an observer must
// see whole-step velocities. Three threads: a block with earlier threads' rows on both
// sides of its own.
TEST(Determinism, DeferredHalfKicksGiveTheStepByStepTrajectory) {
    for (int threads : {1, 2, 3}) {
        core::Engine one = dense_flow(threads), chunked = dense_flow(threads);
        EveryNth watch(250);
        core::Observer* observers[] = {&watch};
        std::vector<EveryNth::Seen> expected;
        for (std::uint64_t s = 1; s <= 3000; ++s) {
            one.advance(1);
            if (s % 250 == 0) expected.push_back({s, one.particles().vx, one.particles().wy});
        }
        chunked.advance(1700, observers);
        chunked.advance(1300, observers);
        EXPECT_EQ(one.particles().x, chunked.particles().x) << threads;
        EXPECT_EQ(one.particles().vz, chunked.particles().vz) << threads;
        EXPECT_EQ(one.particles().wx, chunked.particles().wx) << threads;
        ASSERT_EQ(watch.seen.size(), expected.size());
        for (std::size_t k = 0; k < expected.size(); ++k) {
            EXPECT_EQ(watch.seen[k].step, expected[k].step);
            EXPECT_EQ(watch.seen[k].vx, expected[k].vx) << "step " << expected[k].step;
            EXPECT_EQ(watch.seen[k].wy, expected[k].wy) << "step " << expected[k].step;
        }
        EXPECT_GT(one.rebuilds(), 1u); // the rebuild path is crossed too
    }
}

namespace {
// Records every step's boundary forces without reading the grains.
class BoundaryLog : public core::Observer {
public:
    bool reads_grains(std::uint64_t) const override { return false; }
    void on_step(const core::StepView& v) override {
        steps.push_back(v.step);
        base.push_back(v.step_boundary_forces.base);
        left.push_back(v.step_boundary_forces.left);
    }
    std::vector<std::uint64_t> steps;
    std::vector<core::Vec3> base, left;
};

bool same_bits(const std::vector<core::Vec3>& a, const std::vector<core::Vec3>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (std::memcmp(&a[k], &b[k], sizeof(core::Vec3)) != 0) return false;
    return true;
}
} // namespace

// On one thread, steps nobody looks at go several to a sweep (multi_front_schedule.cpp): the
// sweeps kept must be bitwise the single steps, those whose list decisions differ (a rebuild
// due inside the sweep) undone. Over 3000 steps of a collapsing packing both happen; the
// boundary forces of every step must be those of single steps too.
TEST(Determinism, MultiStepSweepsGiveTheStepByStepTrajectory) {
    // At rest, and sliding down the channel at 20 sqrt(gD) (the mean drift then changes by
    // 2e-3 D a step, so a sweep's fronts must predict the single steps' c to decide alike).
    for (const double slide : {0.0, 20.0}) {
        core::Engine one = dense_flow(1), swept = dense_flow(1);
        if (slide != 0.0) {
            core::EngineState a = one.state(), b = swept.state();
            for (double& v : a.particles.vx) v += slide;
            for (double& v : b.particles.vx) v += slide;
            one = core::Engine(one.params(), std::move(a));
            swept = core::Engine(swept.params(), std::move(b));
        }
        BoundaryLog single_log, swept_log;
        for (std::uint64_t s = 0; s < 3000; ++s) {
            core::Observer* observers[] = {&single_log};
            one.advance(1, observers);
        }
        core::Observer* observers[] = {&swept_log};
        swept.advance(3000, observers);
        EXPECT_EQ(one.multi_steps(), 0u); // advance(1) has no step to fuse
        EXPECT_GT(swept.multi_steps(), 2000u) << slide;
        EXPECT_GT(swept.multi_step_rollbacks(), 0u) << slide;
        EXPECT_EQ(one.rebuilds(), swept.rebuilds()) << slide;
        EXPECT_GT(one.rebuilds(), 3u) << slide;
        for (auto field : {&core::Particles::x, &core::Particles::z, &core::Particles::vx,
                           &core::Particles::vz, &core::Particles::wy})
            EXPECT_EQ(one.particles().*field, swept.particles().*field) << slide;
        EXPECT_EQ(single_log.steps, swept_log.steps);
        EXPECT_TRUE(same_bits(single_log.base, swept_log.base)) << slide;
        EXPECT_TRUE(same_bits(single_log.left, swept_log.left)) << slide;
    }
}

// The engine's fast path (Verlet list, cells, thread blocks, fused kicks, multi-step sweeps)
// against the plain reference stepper (core/reference_stepper.hpp), for every law, with and
// without the rolling couple.
//
// The state: 400 grains of a 10 % polydisperse lattice collapsed for three time units onto the
// base of a 8 x 8 channel at 30 degrees (the lower layers dense, hundreds of contacts, base
// and side walls touched), restarted with empty histories in both. Then 2000 steps (about 40
// contact times: histories build up, contacts open and close, the list is rebuilt). The two
// sum the same forces in another order, so they differ by rounding (1e-16) amplified by the
// packing's chaos: measured 1e-12 in position and 2e-10 in velocity and spin (linear law),
// checked to 1e-9 and 1e-8. A wrong history moves grains by far more: the engine carried a
// pair's history unnegated when a re-sort swapped its grains' rows, and stood 0.037 D and
// 0.47 sqrt(gD) away from the reference here.
#include "core/engine.hpp"
#include "core/reference_stepper.hpp"
#include "fixtures.hpp"
#include "io/checkpoint_file.hpp"
#include "setup/glued_monolayer.hpp"
#include "setup/lattice_packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

using namespace chuteflow;
using namespace chuteflow::testing;

namespace {

core::EngineParams params_for(core::ContactLawKind model, bool bumpy, int threads,
                              double rolling_friction = 0.0) {
    core::EngineParams p = paper_params();
    p.grain_contact.rolling_friction = p.boundary_contact.rolling_friction = rolling_friction;
    p.channel = {8.0, 8.0, false};
    p.gravity = incline_gravity(30.0);
    p.threads = threads;
    if (bumpy) p.base = setup::random_monolayer(p.channel, 1.0, 2);
    if (model == core::ContactLawKind::hertz) {
        for (core::ContactMaterial* m : {&p.grain_contact, &p.boundary_contact}) {
            m->law = core::ContactLawKind::hertz;
            m->youngs_modulus = 1e7;
            m->poisson_ratio = 0.3;
        }
        p.dt = core::shortest_contact_time(p.grain_contact, p.boundary_contact, 0.9 * 0.9 * 0.9,
                                           0.45) /
               core::kAutoStepsPerContact;
    }
    return p;
}

// The collapsed state, as fresh grains (no history).
core::Particles collapsed(const core::EngineParams& params) {
    setup::PackingSpec spec{params.channel, 400, 1.0, 0.1, 0.1, 5, params.base.empty() ? 0.0 : 1.0};
    core::Engine e(params, setup::lattice_packing(spec));
    e.advance(static_cast<std::uint64_t>(3.0 / params.dt));
    return e.particles();
}

struct Gap {
    double position = 0, velocity = 0, spin = 0;
};

Gap compare(const core::Particles& fast, const core::Particles& reference,
            const core::Channel& channel) {
    std::vector<std::size_t> at(fast.size());
    for (std::size_t i = 0; i < fast.size(); ++i) at[fast.id[i]] = i;
    Gap g;
    for (std::size_t k = 0; k < reference.size(); ++k) {
        const std::size_t i = at[reference.id[k]];
        double dx = fast.x[i] - reference.x[k], dy = fast.y[i] - reference.y[k];
        channel.minimum_image(dx, dy);
        g.position = std::max(
            {g.position, std::abs(dx), std::abs(dy), std::abs(fast.z[i] - reference.z[k])});
        g.velocity = std::max({g.velocity, std::abs(fast.vx[i] - reference.vx[k]),
                               std::abs(fast.vy[i] - reference.vy[k]),
                               std::abs(fast.vz[i] - reference.vz[k])});
        g.spin = std::max({g.spin, std::abs(fast.wx[i] - reference.wx[k]),
                           std::abs(fast.wy[i] - reference.wy[k]),
                           std::abs(fast.wz[i] - reference.wz[k])});
    }
    return g;
}

// Grains with random velocities of 10 sqrt(gD) per component added: a hot gas.
core::Particles stirred(core::Particles p) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> kick(0.0, 10.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.vx[i] += kick(rng);
        p.vy[i] += kick(rng);
        p.vz[i] += kick(rng);
    }
    return p;
}

// 2000 steps of the engine (with each thread count) and of the reference from the collapsed
// packing: the same grains and boundary forces, to the rounding of the packing's chaos.
void expect_engine_follows_reference(core::ContactLawKind model, bool bumpy,
                                     double rolling_friction, std::initializer_list<int> threads) {
    const core::EngineParams params = params_for(model, bumpy, 1, rolling_friction);
    const core::Particles start = collapsed(params);
    core::ReferenceStepper reference(params, start);
    for (int s = 0; s < 2000; ++s) reference.step();
    const std::string name =
        std::string(model == core::ContactLawKind::hertz ? "hertz" : "linear") +
        (bumpy ? ", bumpy base" : ", flat base") +
        (rolling_friction > 0 ? ", rolling friction " + std::to_string(rolling_friction) : "");
    for (int t : threads) {
        core::Engine engine(params_for(model, bumpy, t, rolling_friction), start);
        engine.advance(2000);
        const Gap g = compare(engine.particles(), reference.particles(), params.channel);
        std::cout << name << ", " << t
                  << " thread(s): largest gap to the reference after 2000 steps: position "
                  << g.position << ", velocity " << g.velocity << ", spin " << g.spin << " ("
                  << engine.rebuilds() << " list rebuilds)\n";
        EXPECT_LT(g.position, 1e-9) << name << t;
        EXPECT_LT(g.velocity, 1e-8) << name << t;
        EXPECT_LT(g.spin, 1e-8) << name << t;
        EXPECT_GT(engine.rebuilds(), 1u);
        const core::BoundaryForces& a = engine.boundary_forces();
        const core::BoundaryForces& b = reference.boundary_forces();
        EXPECT_NEAR(a.base.x, b.base.x, 1e-9 * std::abs(b.base.z)) << name << t;
        EXPECT_NEAR(a.base.z, b.base.z, 1e-9 * std::abs(b.base.z)) << name << t;
        EXPECT_NEAR(a.left.y, b.left.y, 1e-9 + 1e-9 * std::abs(b.left.y)) << name;
        EXPECT_LT(b.base.z, -100.0); // the base carries the packing (400 grains)
    }
}

} // namespace

TEST(ReferenceStepper, TheEngineFollowsTheSpecificationToRounding) {
    for (const auto model : {core::ContactLawKind::linear, core::ContactLawKind::hertz})
        for (const bool bumpy : {false, true})
            expect_engine_follows_reference(model, bumpy, 0.0, {1, 2, 3});
}

// The rolling couple (core/rolling_resistance.hpp) on every contact, grains and boundaries:
// its history carried through re-sorts (swap sign +1), kept in the boundary slots, saved and
// restored by the multi-step sweeps like the shear's.
TEST(ReferenceStepper, TheEngineWithRollingResistanceFollowsTheSpecificationToRounding) {
    expect_engine_follows_reference(core::ContactLawKind::linear, false, 0.1, {1, 2});
    expect_engine_follows_reference(core::ContactLawKind::linear, true, 0.1, {1, 2});
    expect_engine_follows_reference(core::ContactLawKind::hertz, true, 0.1, {1, 2});
}

// With the rolling couple, an engine continued from its state (the 6-component histories)
// ends bitwise where the uninterrupted one does.
TEST(ReferenceStepper, AnEngineWithRollingResistanceContinuesBitwiseFromItsState) {
    const core::EngineParams params = params_for(core::ContactLawKind::linear, true, 2, 0.1);
    const core::Particles start = collapsed(params);
    core::Engine whole(params, start);
    whole.advance(600);
    core::Engine first(params, start);
    first.advance(300);
    ASSERT_EQ(first.state().list.history().components(), 6);
    core::Engine continued(params, first.state());
    continued.advance(300);
    EXPECT_EQ(continued.particles().x, whole.particles().x);
    EXPECT_EQ(continued.particles().wy, whole.particles().wy);
    // Through the checkpoint file's format, on a bumpy base and on a flat one (whose glued
    // grains' slots are empty): the same.
    for (const bool bumpy : {true, false}) {
        const core::EngineParams p = params_for(core::ContactLawKind::linear, bumpy, 2, 0.1);
        core::Engine a(p, start), b(p, start);
        a.advance(600);
        b.advance(300);
        io::RunCheckpoint c;
        c.engine = b.state();
        core::Engine resumed(p, io::decode_checkpoint(io::encode_checkpoint(c)).engine);
        resumed.advance(300);
        EXPECT_EQ(resumed.particles().x, a.particles().x) << bumpy;
        EXPECT_EQ(resumed.particles().wz, a.particles().wz) << bumpy;
    }
    // A state of another layout (a run without the couple) is refused.
    EXPECT_THROW(core::Engine(params_for(core::ContactLawKind::linear, true, 2), first.state()),
                 std::invalid_argument);
}

// An automatic skin (EngineParams::skin = 0) changes from list to list: every list must still
// hold every touching pair. The collapsed packing, stirred (random velocities of 10 sqrt(gD)
// per component): its lists of 0.1 D wear out within ~15 steps, so the skin grows (and
// shrinks back as the gas cools).
TEST(ReferenceStepper, AnAutomaticSkinFollowsTheSpecificationToRounding) {
    for (const bool bumpy : {false, true}) {
        core::EngineParams params = params_for(core::ContactLawKind::linear, bumpy, 1);
        const core::Particles start = stirred(collapsed(params));
        core::ReferenceStepper reference(params, start);
        for (int s = 0; s < 2000; ++s) reference.step();
        params.skin = 0.0;
        for (int threads : {1, 2}) {
            params.threads = threads;
            core::Engine engine(params, start);
            double thickest = 0.0;
            for (int piece = 0; piece < 100; ++piece) {
                engine.advance(20);
                thickest = std::max(thickest, engine.list_skin());
            }
            const Gap g = compare(engine.particles(), reference.particles(), params.channel);
            std::cout << (bumpy ? "bumpy" : "flat") << " base, " << threads
                      << " thread(s), automatic skin (up to " << thickest << " D, "
                      << engine.rebuilds() << " lists): largest gap to the reference: position "
                      << g.position << ", velocity " << g.velocity << ", spin " << g.spin << "\n";
            EXPECT_GT(thickest, 1.5 * core::SkinBounds::kInitial);
            // A hot gas amplifies the rounding's differences (summation order) faster than
            // the settled packing above: 1e-8 after 2000 steps; a pair missing from a list
            // would lose a whole collision's impulse, ~10 sqrt(gD).
            EXPECT_LT(g.position, 1e-8);
            EXPECT_LT(g.velocity, 1e-6);
            EXPECT_LT(g.spin, 1e-6);
        }
    }
}

// The automatic skin's state (the list's skin and build step) is part of the engine's: an
// engine continued from its state mid-run chooses the same skins and ends bitwise where the
// uninterrupted one does.
TEST(ReferenceStepper, AnAutomaticSkinContinuesBitwiseFromTheEnginesState) {
    core::EngineParams params = params_for(core::ContactLawKind::linear, false, 1);
    params.skin = 0.0;
    const core::Particles start = stirred(collapsed(params));
    for (int threads : {1, 2}) {
        params.threads = threads;
        core::Engine whole(params, start);
        whole.advance(600);
        core::Engine first(params, start);
        first.advance(300);
        EXPECT_GT(first.list_skin(), core::SkinBounds::kInitial); // mid-choice
        core::Engine continued(params, first.state());
        continued.advance(300);
        EXPECT_EQ(continued.list_skin(), whole.list_skin());
        EXPECT_EQ(continued.rebuilds(), whole.rebuilds());
        EXPECT_EQ(continued.particles().x, whole.particles().x);
        EXPECT_EQ(continued.particles().vz, whole.particles().vz);
        EXPECT_EQ(continued.particles().wy, whole.particles().wy);
        // A state that does not say its list's skin (an older checkpoint's) is rebuilt at once.
        core::EngineState unknown = first.state();
        unknown.list_skin = 0.0;
        core::Engine guessed(params, std::move(unknown));
        guessed.advance(1);
        EXPECT_EQ(guessed.rebuilds(), first.rebuilds() + 1);
    }
}

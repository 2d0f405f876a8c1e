// Google Benchmark micro-benchmarks of the engine's pieces. Items are grain-steps (or
// contacts): the reported items_per_second is the throughput on one core.
#include "core/cell_grid.hpp"
#include "core/contact_batch.hpp"
#include "core/engine.hpp"
#include "core/linear_spring_dashpot.hpp"
#include "core/neighbor_list.hpp"
#include "core/time_step.hpp"
#include "measure/field_accumulator.hpp"
#include "measure/timeseries_observer.hpp"
#include "setup/lattice_packing.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

using namespace chuteflow;

namespace {
core::EngineParams channel_params(double length, double width, int threads) {
    core::EngineParams p;
    p.channel = {length, width, false};
    p.grain_contact = {2e5, 2.0 / 7.0, 0.972, 0.33, 0.0};
    p.boundary_contact = {2e5, 2.0 / 7.0, 0.8, 0.596, 0.0};
    const double t = 35.0 * std::numbers::pi / 180.0;
    p.gravity = {std::sin(t), 0.0, -std::cos(t)};
    p.dt = 1e-4;
    p.threads = threads;
    return p;
}

// A settled, flowing bed: the packing is let fall for one time unit first.
core::Engine settled_bed(std::size_t grains, int threads) {
    const auto params = channel_params(20.0, 68.0 * static_cast<double>(grains) / 12987.0, threads);
    setup::PackingSpec spec{params.channel, grains, 1.0, 0.0, 0.1, 1};
    core::Engine engine(params, setup::lattice_packing(spec));
    engine.advance(10000);
    return engine;
}
} // namespace

static void BM_ContactLaw(benchmark::State& state) {
    const core::LinearSpringDashpot law({2e5, 2.0 / 7.0, 0.972, 0.33, 0.0}, 1e-4);
    core::LawHistory<core::LinearSpringDashpot> shear{1e-5, 0, 0};
    const core::ContactKinematics c{{0.0, 0.6, 0.8}, 1e-4, {0.1, -0.2, -0.05}, 0.5, 0.25, {}};
    for (auto _ : state) {
        benchmark::DoNotOptimize(law.apply(c, shear));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ContactLaw);

// The same law on a batch of 256 touching pairs in lanes (core/contact_batch.hpp): the
// contacts are independent, as in the engine's grain-grain rows.
static void BM_ContactBatch(benchmark::State& state) {
    using B = core::ContactBatch;
    using Law = core::LinearSpringDashpot;
    const Law law({2e5, 2.0 / 7.0, 0.972, 0.33, 0.0}, 1e-4);
    constexpr std::size_t kContacts = 256;
    B batch;
    batch.reset<Law>(kContacts, 1);
    for (std::size_t e = 0; e < kContacts; ++e) {
        double* c = batch.at<Law>(e);
        const double a = 0.1 * static_cast<double>(e); // directions around a cone
        const double d[] = {0.6 * std::cos(a), 0.6 * std::sin(a), 0.8 * 0.9999};
        for (int f = 0; f < B::Layout<Law>::kFields; ++f) c[f * B::kWidth] = 0.0;
        c[B::dx * B::kWidth] = d[0], c[B::dy * B::kWidth] = d[1], c[B::dz * B::kWidth] = d[2];
        c[B::r2 * B::kWidth] = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        c[B::ri * B::kWidth] = c[B::rj * B::kWidth] = 0.5;
        c[B::mi * B::kWidth] = c[B::mj * B::kWidth] = 1.0;
        c[B::vix * B::kWidth] = 0.1, c[B::viy * B::kWidth] = -0.2, c[B::wjz * B::kWidth] = 0.3;
        c[B::kHistoryField * B::kWidth] = 1e-5; // the shear displacement's x
    }
    batch.end_row(kContacts);
    for (auto _ : state) {
        benchmark::DoNotOptimize(batch.evaluate(law));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kContacts);
}
BENCHMARK(BM_ContactBatch);

static void BM_EngineStep(benchmark::State& state) {
    core::Engine engine =
        settled_bed(static_cast<std::size_t>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state) engine.advance(100);
    state.SetItemsProcessed(state.iterations() * 100 * state.range(0));
    state.counters["rebuilds"] = static_cast<double>(engine.rebuilds());
}
BENCHMARK(BM_EngineStep)
    ->Args({12987, 1})
    ->Args({12987, 2})
    ->Args({51948, 1})
    ->Unit(benchmark::kMillisecond);

// Neighbour search from scratch: binning, re-ordering, list construction.
static void BM_NeighborListBuild(benchmark::State& state) {
    const core::Engine engine = settled_bed(12987, 1);
    const core::Channel ch = engine.params().channel;
    core::PairList list;
    core::NeighborList builder;
    for (auto _ : state) {
        core::Particles p = engine.particles();
        core::CellGrid grid;
        grid.bin(p, ch, 1.1);
        p.permute(grid.order());
        builder.rebuild(list, p, grid, ch, 0.1, grid.order(), static_cast<int>(state.range(0)));
        benchmark::DoNotOptimize(list.pairs());
    }
    state.SetItemsProcessed(state.iterations() * 12987);
}
BENCHMARK(BM_NeighborListBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Wall contacts alone: a spaced monolayer of grains sliding on the base between side walls.
static void BM_WallContacts(benchmark::State& state) {
    auto params = channel_params(20.0, 68.0, 1);
    core::Particles p;
    for (int i = 0; i < 18; ++i)
        for (int j = 0; j < 60; ++j)
            p.add(0.5 + 1.1 * i, 0.5 + 1.12 * j, 0.5 - 1e-5, 1.0, 0, 0, 0, 0, 0, 1.0);
    core::Engine engine(params, p);
    for (auto _ : state) engine.advance(100);
    state.SetItemsProcessed(state.iterations() * 100 * static_cast<std::int64_t>(p.size()));
}
BENCHMARK(BM_WallContacts)->Unit(benchmark::kMillisecond);

// The observers' cost per sample, to compare with 1000 steps (a sample every 0.1 at dt = 1e-4).
static void BM_TimeseriesSample(benchmark::State& state) {
    const core::Engine engine = settled_bed(12987, 1);
    for (auto _ : state)
        benchmark::DoNotOptimize(
            measure::sample_state(engine.particles(), engine.params().channel, 0.0));
    state.SetItemsProcessed(state.iterations() * 12987);
}
BENCHMARK(BM_TimeseriesSample)->Unit(benchmark::kMicrosecond);

static void BM_FieldSample(benchmark::State& state) {
    const core::Engine engine = settled_bed(12987, 1);
    measure::FieldAccumulator fields(engine.params().channel, 1.0,
                                     static_cast<int>(state.range(0)));
    for (auto _ : state) fields.add_sample(engine.particles());
    state.SetItemsProcessed(state.iterations() * 12987);
}
BENCHMARK(BM_FieldSample)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

// The cell-binned Verlet list against a brute-force search, periodic images included.
#include "core/cell_grid.hpp"
#include "core/contact_laws.hpp"
#include "core/neighbor_list.hpp"
#include "setup/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

using namespace chuteflow;

namespace {
core::Particles random_grains(std::size_t n, const core::Channel& ch, double zmax,
                              std::uint64_t seed) {
    setup::Random rng(seed);
    core::Particles p;
    for (std::size_t i = 0; i < n; ++i)
        p.add(rng.uniform() * ch.length, rng.uniform() * ch.width, rng.uniform() * zmax, 0, 0, 0, 0,
              0, 0, 0.8 + 0.4 * rng.uniform());
    return p;
}

std::set<std::pair<std::uint32_t, std::uint32_t>>
brute_force(const core::Particles& p, const core::Channel& ch, double skin) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
            const double dz = p.z[i] - p.z[j];
            ch.minimum_image(dx, dy);
            const double cut = p.radius[i] + p.radius[j] + skin;
            if (dx * dx + dy * dy + dz * dz < cut * cut)
                pairs.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
        }
    return pairs;
}

core::CellGrid expect_matches_brute_force(const core::Channel& ch, core::Particles p) {
    const double skin = 0.15;
    const auto expected = brute_force(p, ch, skin);
    core::CellGrid grid;
    grid.bin(p, ch, 1.2 + skin);
    p.permute(grid.order());
    core::PairList list;
    core::NeighborList builder;
    builder.rebuild(list, p, grid, ch, skin, grid.order());
    std::set<std::pair<std::uint32_t, std::uint32_t>> found;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t k = list.row_begin(i); k < list.row_end(i); ++k) {
            const std::uint32_t j = list.partner(k);
            EXPECT_GT(j, i);
            const bool inserted =
                found.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])}).second;
            EXPECT_TRUE(inserted) << "pair listed twice";
        }
    EXPECT_EQ(found, expected);
    EXPECT_GT(expected.size(), 100u);
    return grid;
}

core::CellGrid expect_matches_brute_force(const core::Channel& ch) {
    return expect_matches_brute_force(ch, random_grains(600, ch, 6.0, 3));
}
} // namespace

TEST(NeighborList, MatchesBruteForceWithSideWalls) {
    expect_matches_brute_force({10.0, 7.0, false});
}

TEST(NeighborList, MatchesBruteForceWhenPeriodicInBothDirections) {
    expect_matches_brute_force({10.0, 7.0, true});
}

TEST(NeighborList, MatchesBruteForceInABoxOfFewCells) {
    // Two or three cells per axis: the periodic stencil must not visit a cell twice.
    expect_matches_brute_force({2.8, 4.0, true});
}

TEST(NeighborList, GrainsFarAboveTheFlowShareATallTopCell) {
    // Touching pairs thrown up to 10^6 D (the top is open): the grid's layers stay bounded
    // (at most max(32, 8 N / columns)) and the list still finds every pair.
    const core::Channel ch{10.0, 7.0, false};
    core::Particles p = random_grains(600, ch, 6.0, 3);
    for (double z : {1e2, 1e3, 1e4, 1e5, 1e6}) {
        p.add(3.0, 3.0, z, 0, 0, 0, 0, 0, 0, 1.0);
        p.add(3.5, 3.2, z + 0.5, 0, 0, 0, 0, 0, 0, 1.0);
    }
    const std::size_t n = p.size();
    const auto d = expect_matches_brute_force(ch, std::move(p)).dims();
    EXPECT_LE(d[2], std::max(32.0, 8.0 * static_cast<double>(n) / (d[0] * d[1])));
    EXPECT_GT(d[2], 4); // the flow itself keeps its layers (6 D of grains)
}

TEST(NeighborList, ALongDiluteChannelGetsWiderColumnsNotMoreCells) {
    // 600 grains in 40 clusters along a channel 10^7 D long (one cluster across the periodic
    // seam): min_cell wide cells would be ~3 * 10^8 columns. The columns are capped at
    // max(4096, N), and the list still finds every pair through the periodic image.
    for (const double length : {1e7, 1e12}) {
        const core::Channel ch{length, 60.0, false};
        setup::Random rng(11);
        core::Particles p;
        for (int cluster = 0; cluster < 40; ++cluster) {
            const double x0 = cluster == 0 ? length - 1.5 : rng.uniform() * length;
            const double y0 = 1.0 + rng.uniform() * 55.0;
            for (int g = 0; g < 15; ++g) {
                const double x = std::fmod(x0 + 3.0 * rng.uniform(), length);
                p.add(x, y0 + 3.0 * rng.uniform(), 3.0 * rng.uniform(), 0, 0, 0, 0, 0, 0,
                      0.8 + 0.4 * rng.uniform());
            }
        }
        const auto d = expect_matches_brute_force(ch, std::move(p)).dims();
        EXPECT_LE(static_cast<double>(d[0]) * d[1], 4096.0) << "length " << length;
        EXPECT_GT(static_cast<double>(d[0]) * d[1], 1024.0) << "length " << length;
    }
}

// A history is that of the row's grain against its partner: carried through a re-sort, the
// shear displacement (i's slip against j) negated for a pair whose grains swapped rows, the
// rolling displacement (even under the swap) not.
TEST(NeighborList, CarriesHistoriesThroughReorderingWithTheirSwapSigns) {
    const core::Channel ch{10.0, 7.0, false};
    core::Particles p = random_grains(300, ch, 4.0, 5);
    core::CellGrid grid;
    grid.bin(p, ch, 1.3);
    p.permute(grid.order());
    using Law = core::WithRolling<core::LinearSpringDashpot>;
    core::PairList list(core::history_layout<Law>());
    core::NeighborList builder;
    builder.rebuild(list, p, grid, ch, 0.1, grid.order());
    ASSERT_GT(list.pairs(), 10u);
    ASSERT_EQ(list.history().components(), 6);
    // Tag each pair's history with its ids: antisymmetric as a slip is (row id - partner id)
    // in the shear components, symmetric (their sum) in the rolling ones.
    const auto tag = [](std::uint32_t a, std::uint32_t b, int h) {
        const double da = static_cast<double>(a), db = static_cast<double>(b);
        return h < 3 ? (h + 1) * (da - db) : (h + 1) * (da + db);
    };
    std::set<std::pair<std::uint32_t, std::uint32_t>> rows_before; // (row id, partner id)
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t k = list.row_begin(i); k < list.row_end(i); ++k) {
            const std::uint32_t a = p.id[i], b = p.id[list.partner(k)];
            for (int h = 0; h < 6; ++h) list.history().component(h)[k] = tag(a, b, h);
            rows_before.insert({a, b});
        }
    // Move grains a little and rebuild (the order changes).
    for (std::size_t i = 0; i < p.size(); ++i)
        p.x[i] = std::fmod(p.x[i] + 0.01 * (i % 5) + 5.0, 10.0);
    grid.bin(p, ch, 1.3);
    const auto order = grid.order();
    p.permute(order);
    builder.rebuild(list, p, grid, ch, 0.1, order);
    std::size_t carried = 0, swapped = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t k = list.row_begin(i); k < list.row_end(i); ++k) {
            const std::uint32_t a = p.id[i], b = p.id[list.partner(k)];
            if (list.history().component(3)[k] == 0.0) continue; // a pair new to the list
            for (int h = 0; h < 6; ++h)
                EXPECT_EQ(list.history().component(h)[k], tag(a, b, h)) << "component " << h;
            ++carried;
            if (rows_before.count({b, a})) ++swapped;
        }
    EXPECT_GT(carried, list.pairs() / 2);
    EXPECT_GT(swapped, 0u); // the re-sort did swap some pairs' rows
}

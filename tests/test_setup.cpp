// Initial states: holdup arithmetic, the lattice packing, both packings' seeds and init
// files.
#include "setup/holdup.hpp"
#include "setup/init_file.hpp"
#include "setup/lattice_packing.hpp"
#include "setup/packing_helpers.hpp"
#include "setup/random_packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
#include <set>

using namespace chuteflow;

TEST(Holdup, MonodisperseCountIsHLW6OverPi) {
    EXPECT_EQ(setup::grains_for_holdup(5.0, 20, 68, 1.0, 0.0), 12987u);
    EXPECT_EQ(setup::grains_for_holdup(20.0, 20, 68, 1.0, 0.0), 51948u);
    EXPECT_NEAR(setup::holdup_of(12987, 20, 68, std::numbers::pi / 6), 5.0, 1e-4);
}

TEST(Holdup, PolydisperseMeanVolumeIsTheMeanCube) {
    // d uniform in [0.5, 1.5]: E[d^3] = (1.5^4 - 0.5^4) / 4 = 1.25.
    EXPECT_NEAR(setup::mean_grain_volume(1.0, 0.5), std::numbers::pi / 6 * 1.25, 1e-15);
}

TEST(LatticePacking, PlacesEveryGrainInsideTheChannelWithoutOverlap) {
    const core::Channel ch{10.0, 12.0, false};
    setup::PackingSpec spec{ch, 1234, 1.0, 0.2, 0.5, 9};
    const core::Particles p = setup::lattice_packing(spec);
    ASSERT_EQ(p.size(), 1234u);
    double px = 0, m = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        EXPECT_GE(p.y[i] - r, 0.0);
        EXPECT_LE(p.y[i] + r, ch.width);
        EXPECT_GE(p.z[i] - r, 0.0);
        EXPECT_GE(p.x[i], 0.0);
        EXPECT_LT(p.x[i], ch.length);
        EXPECT_GE(r, 0.4 - 1e-12);
        EXPECT_LE(r, 0.6 + 1e-12);
        px += p.mass[i] * p.vx[i];
        m += p.mass[i];
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
            ch.minimum_image(dx, dy);
            const double dz = p.z[i] - p.z[j];
            ASSERT_GT(std::sqrt(dx * dx + dy * dy + dz * dz), r + p.radius[j]);
        }
    }
    EXPECT_NEAR(px / m, 0.0, 1e-12); // starts from rest
}

TEST(Packings, SameSeedSamePackingOtherSeedOther) {
    const core::Channel ch{10.0, 12.0, false};
    for (const auto packing : {&setup::lattice_packing, &setup::random_packing}) {
        const auto a = packing({ch, 500, 1.0, 0.1, 0.1, 1});
        const auto b = packing({ch, 500, 1.0, 0.1, 0.1, 1});
        const auto c = packing({ch, 500, 1.0, 0.1, 0.1, 2});
        EXPECT_EQ(a.x, b.x);
        EXPECT_EQ(a.z, b.z);
        EXPECT_EQ(a.radius, b.radius);
        EXPECT_EQ(a.vx, b.vx);
        EXPECT_NE(a.vx, c.vx);
        if (packing == &setup::random_packing) {
            EXPECT_NE(a.x, c.x); // the lattice's sites stay
        }
    }
}

namespace {
std::string write_file(const std::string& name, const std::string& content) {
    const auto path = std::filesystem::temp_directory_path() / name;
    std::ofstream(path) << content;
    return path.string();
}

std::string init_error(const std::string& content) {
    const std::string path = write_file("chuteflow_init_test.csv", content);
    try {
        setup::read_init_file(path, {10.0, 10.0, false}, 1.0);
    } catch (const setup::InitFileError& e) {
        const std::string msg = e.what();
        return msg.substr(msg.find(": ") + 2); // drop the path
    }
    return {};
}
} // namespace

TEST(InitFile, ReadsGrainsWithOptionalSpinAndDiameter) {
    const std::string path = write_file("chuteflow_init_ok.csv", "x,y,z,vx,vy,vz,wx,wy,wz,d\n"
                                                                 "1,2,0.6,0.1,0,0,0,1,0,1.2\n"
                                                                 "12,5,3,0,0,0,0,0,0,1\n");
    const core::Particles p = setup::read_init_file(path, {10.0, 10.0, false}, 1.0);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_EQ(p.radius[0], 0.6);
    EXPECT_EQ(p.wy[0], 1.0);
    EXPECT_NEAR(p.mass[0], 1.2 * 1.2 * 1.2, 1e-15);
    EXPECT_EQ(p.x[1], 2.0); // wrapped into [0, L)
}

TEST(InitFile, RefusesBadFilesNamingTheRow) {
    EXPECT_EQ(init_error("x,y,z,vx,vy\n1,1,1,0,0\n"), "row 1: missing column 'vz'");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz,q\n"), "row 1: unknown column 'q'");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz\n1,1,1,0,0,0\n1,2,abc,0,0,0\n"),
              "row 3: column z: 'abc' is not a number");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz\n1,1,1,0,nan,0\n"),
              "row 2: column vy: value is not finite");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz\n1,1,1,0,0\n"), "row 2: 5 values for 6 columns");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz\n1,11,1,0,0,0\n"),
              "row 2: grain centre (1, 11, 1) is outside the channel");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz\n1,5,0.3,0,0,0\n"),
              "row 2: grain overlaps a wall by more than 0.05 of its diameter");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz\n1,5,3,0,0,0\n1.5,5,3,0,0,0\n"),
              "rows 2 and 3 overlap by 0.5 D (more than 0.05 of a diameter)");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz\n"), "holds no grains");
    EXPECT_EQ(init_error("x,y,z,vx,vy,vz,wx\n1,5,3,0,0,0,0\n"),
              "row 1: give all of wx, wy, wz or none");
}

TEST(InitFile, MissingFileIsNamed) {
    EXPECT_THROW(setup::read_init_file("/nonexistent/grains.csv", {10, 10, false}, 1.0),
                 setup::InitFileError);
}

// The sparse partial shuffle gives the sites a full shuffle of [0, n) would (the packings,
// hence every run's initial state, stay those of earlier versions), and a layer of 10^12
// sites costs nothing.
TEST(RandomSubset, MatchesAFullFisherYatesAndScalesWithK) {
    for (std::uint64_t seed : {1u, 7u, 2015u})
        for (std::size_t n : {1u, 10u, 1000u})
            for (std::size_t k : {std::size_t{0}, n / 3, n}) {
                setup::Random a(seed), b(seed);
                std::vector<std::size_t> order(n);
                std::iota(order.begin(), order.end(), 0);
                for (std::size_t i = 0; i < k; ++i) std::swap(order[i], order[i + b.below(n - i)]);
                order.resize(k);
                std::sort(order.begin(), order.end());
                EXPECT_EQ(setup::random_subset(n, k, a), order) << n << " " << k;
            }
    setup::Random rng(3);
    const auto huge = setup::random_subset(1'000'000'000'000, 999, rng);
    ASSERT_EQ(huge.size(), 999u);
    EXPECT_EQ(std::set<std::size_t>(huge.begin(), huge.end()).size(), 999u);
    EXPECT_LT(huge.back(), 1'000'000'000'000u);
}

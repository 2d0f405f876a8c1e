// Coarse-grained fields against packings and velocities whose fields are known exactly.
#include "measure/coarse_graining.hpp"
#include "measure/field_accumulator.hpp"
#include "setup/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace chuteflow;

namespace {
double nu_at(const analysis::FieldMaps& m, std::size_t iy, std::size_t iz) {
    return m.bins.nu[iz * m.ny + iy];
}
} // namespace

TEST(CoarseGraining, SlabFractionsOfASphereSumToOneAndMatchTheCapVolume) {
    // A cap of height h has volume pi h^2 (3r - h) / 3.
    const double r = 0.5, h = 0.2;
    const double cap =
        std::numbers::pi * h * h * (3 * r - h) / 3 / (4.0 / 3 * std::numbers::pi * r * r * r);
    EXPECT_NEAR(measure::sphere_slab_fraction(0.0, r, r - h, 10.0), cap, 1e-15);
    double total = 0;
    measure::for_each_slab_share(3.37, 0.5, 0.3, 100, false,
                                 [&](std::size_t, double f) { total += f; });
    EXPECT_NEAR(total, 1.0, 1e-14);
}

TEST(Fields, SimpleCubicLatticeHasPiOverSixInTheBulkWhateverTheBinOffset) {
    for (double offset : {0.0, 0.5, 0.21}) {
        core::Channel ch{6.0, 8.0, true};
        core::Particles p;
        for (int ix = 0; ix < 6; ++ix)
            for (int iy = 0; iy < 8; ++iy)
                for (int iz = 0; iz < 6; ++iz)
                    p.add(ix + 0.5, iy + offset, iz + 0.5 + offset, 0, 0, 0, 0, 0, 0, 1.0);
        measure::FieldAccumulator f(ch, 1.0, 1);
        f.add_sample(p);
        const auto m = f.maps();
        for (std::size_t iy = 0; iy < m.ny; ++iy)
            for (std::size_t iz = 1; iz < 5; ++iz)
                EXPECT_NEAR(nu_at(m, iy, iz), std::numbers::pi / 6, 1e-12) << offset;
    }
}

TEST(Fields, FccLatticeHasItsPackingFractionWhereBinsResolveIt) {
    // Cubic cell a = sqrt(2) (touching spheres of diameter 1); the (y, z) projection is a
    // square lattice of spacing a / 2, which bins of a / 2 resolve exactly.
    const double a = std::sqrt(2.0);
    const int cells = 6;
    core::Channel ch{cells * a, cells * a, true};
    core::Particles p;
    const double basis[4][3] = {{0, 0, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}, {0.5, 0.5, 0}};
    for (int i = 0; i < cells; ++i)
        for (int j = 0; j < cells; ++j)
            for (int k = 0; k < cells; ++k)
                for (const auto& b : basis)
                    p.add((i + b[0]) * a + 0.1, (j + b[1]) * a + 0.1, (k + b[2]) * a + 1.0, 0, 0, 0,
                          0, 0, 0, 1.0);
    measure::FieldAccumulator f(ch, a / 2, 1);
    f.add_sample(p);
    const auto m = f.maps();
    const double fcc = std::numbers::pi / (3 * std::sqrt(2.0)); // 0.7405
    for (std::size_t iy = 0; iy < m.ny; ++iy)
        for (std::size_t iz = 4; iz < 2 * cells - 2; ++iz)
            EXPECT_NEAR(nu_at(m, iy, iz), fcc, 1e-12);
}

TEST(Fields, GrainVolumeIsConservedIncludingAtWallsAndBase) {
    core::Channel ch{10.0, 7.3, false};
    setup::Random rng(4);
    core::Particles p;
    for (int i = 0; i < 400; ++i) {
        const double d = 0.8 + 0.4 * rng.uniform();
        // Some pressed slightly into the walls and the base.
        p.add(10 * rng.uniform(), 0.38 + 6.54 * rng.uniform(), 0.38 + 5 * rng.uniform(), 0, 0, 0, 0,
              0, 0, d);
    }
    measure::FieldAccumulator f(ch, 0.7, 2);
    f.add_sample(p);
    f.add_sample(p);
    const auto m = f.maps();
    double volume = 0, expected = 0;
    for (double nu : m.bins.nu) volume += nu * m.bin_y * m.bin_z * ch.length;
    for (double r : p.radius) expected += 4.0 / 3 * std::numbers::pi * r * r * r;
    EXPECT_NEAR(volume, expected, 1e-9 * expected);
}

TEST(Fields, TemperatureAndVelocityOfPrescribedVelocities) {
    // Grains centred in bins (each wholly inside one bin) moving at v0 +- u along x,
    // v0 +- w along z: mean (v0, 0, 0), T = (u^2 + w^2) / 3.
    core::Channel ch{8.0, 4.0, true};
    core::Particles p;
    const double v0 = 2.0, u = 0.3, w = 0.1;
    for (int ix = 0; ix < 8; ++ix)
        for (int iy = 0; iy < 4; ++iy) {
            const double s = (ix % 2) ? 1.0 : -1.0;
            p.add(ix + 0.5, iy + 0.5, 2.5, v0 + s * u, 0, s * w, 0, 0, 0, 1.0);
        }
    measure::FieldAccumulator f(ch, 1.0, 1);
    f.add_sample(p);
    const auto m = f.maps();
    const std::size_t b = 2 * m.ny + 1;
    EXPECT_NEAR(m.bins.vx[b], v0, 1e-14);
    EXPECT_NEAR(m.bins.vz[b], 0.0, 1e-14);
    EXPECT_NEAR(m.bins.T[b], (u * u + w * w) / 3, 1e-14);
    EXPECT_EQ(m.bins.T[0], 0.0); // an empty bin
    // The profile band |y - W/2| <= 5 covers this narrow channel whole.
    const auto pr = f.profile();
    EXPECT_NEAR(pr.bins.T[2], (u * u + w * w) / 3, 1e-14);
    EXPECT_NEAR(pr.bins.nu[2], 32 * std::numbers::pi / 6 / (8.0 * 4.0), 1e-14);
}

TEST(Fields, TimeAverageOfTwoSamples) {
    core::Channel ch{4.0, 4.0, true};
    core::Particles a, b;
    a.add(1.5, 1.5, 1.5, 1.0, 0, 0, 0, 0, 0, 1.0);
    b.add(1.5, 1.5, 1.5, 3.0, 0, 0, 0, 0, 0, 1.0);
    measure::FieldAccumulator f(ch, 1.0, 1);
    f.add_sample(a);
    f.add_sample(b);
    const auto m = f.maps();
    const std::size_t bin = 1 * m.ny + 1;
    EXPECT_NEAR(m.bins.vx[bin], 2.0, 1e-15);
    EXPECT_NEAR(m.bins.T[bin], 1.0 / 3.0, 1e-15); // <(v - 2)^2> / 3 over time
    EXPECT_NEAR(m.bins.nu[bin], std::numbers::pi / 6 / 4.0, 1e-15);
}

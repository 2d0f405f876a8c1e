// Coarse-grained fields against packings and velocities whose fields are known exactly.
#include "analysis/rheology.hpp"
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

namespace {
// Grains centred in the bins of the row z = 2.5 of an 8 x 4 periodic channel (each wholly
// inside one bin, eight a bin at one position) moving at v0 + s u along x and s w along z,
// s = +-1 alternately along x.
constexpr double kV0 = 2.0, kU = 0.3, kW = 0.1;
core::Particles alternating_row() {
    core::Particles p;
    for (int ix = 0; ix < 8; ++ix)
        for (int iy = 0; iy < 4; ++iy) {
            const double s = (ix % 2) ? 1.0 : -1.0;
            p.add(ix + 0.5, iy + 0.5, 2.5, kV0 + s * kU, 0, s * kW, 0, 0, 0, 1.0);
        }
    return p;
}
} // namespace

TEST(Fields, VelocityAndDensityOfPrescribedVelocities) {
    // Mean (v0, 0, 0); the fit is the bin's mean, and T the unbiased variance
    // 8/7 (u^2 + w^2) / 3.
    core::Channel ch{8.0, 4.0, true};
    const core::Particles p = alternating_row();
    const double v0 = kV0, u = kU, w = kW;
    measure::FieldAccumulator f(ch, 1.0, 1);
    f.add_sample(p);
    const auto m = f.maps();
    const std::size_t b = 2 * m.ny + 1;
    EXPECT_NEAR(m.bins.vx[b], v0, 1e-14);
    EXPECT_NEAR(m.bins.vz[b], 0.0, 1e-14);
    EXPECT_NEAR(m.bins.T[b], 8.0 / 7.0 * (u * u + w * w) / 3, 1e-14);
    EXPECT_EQ(m.bins.T[0], 0.0); // an empty bin
    // The profile band |y - W/2| <= 5 covers this narrow channel whole: 32 grains a bin,
    // at four y offsets (fitted with a y gradient, which is zero here).
    const auto pr = f.profile();
    EXPECT_NEAR(pr.bins.T[2], 32.0 / 30.0 * (u * u + w * w) / 3, 1e-13);
    EXPECT_NEAR(pr.bins.nu[2], 32 * std::numbers::pi / 6 / (8.0 * 4.0), 1e-14);
}

// The stress's kinetic part is the bin's mass per volume times the velocities' covariance
// (the unbiased estimate, as T: n / (n - 1) for n grains at one position): the alternating
// row gives xx = rho u^2, zz = rho w^2, xz = rho u w, and trace / 3 = rho_p nu T.
TEST(Fields, KineticStressIsTheVelocityCovariance) {
    core::Channel ch{8.0, 4.0, true};
    const core::Particles p = alternating_row();
    const double u = kU, w = kW;
    measure::FieldAccumulator f(ch, 1.0, 1);
    const std::vector<core::ContactForce> none;
    f.add_sample(p, &none);
    const auto m = f.maps();
    const std::size_t b = 2 * m.ny + 1;
    const double rho = 8.0 / 8.0; // eight grains of unit mass in a bin of volume 8
    const double unbiased = 8.0 / 7.0;
    const auto& k = m.bins.stress_kinetic;
    EXPECT_NEAR(k[0][b], rho * unbiased * u * u, 1e-14);
    EXPECT_NEAR(k[1][b], 0.0, 1e-14);
    EXPECT_NEAR(k[2][b], rho * unbiased * w * w, 1e-14);
    EXPECT_NEAR(k[4][b], rho * unbiased * u * w, 1e-14);
    EXPECT_NEAR(k[3][b], 0.0, 1e-14);
    EXPECT_NEAR((k[0][b] + k[1][b] + k[2][b]) / 3.0,
                analysis::kGrainDensity * m.bins.nu[b] * m.bins.T[b], 1e-14);
    EXPECT_EQ(m.bins.stress[7][b], k[4][b]); // zx: no contacts, the kinetic xz
    // Samples without their contacts carry no stress at all.
    measure::FieldAccumulator bare(ch, 1.0, 1);
    bare.add_sample(p);
    EXPECT_FALSE(bare.maps().bins.has_stress());
    EXPECT_TRUE(bare.wall_profile().fx.empty());
}

TEST(Fields, TimeAverageOfTwoSamples) {
    core::Channel ch{4.0, 4.0, true};
    core::Particles a, b;
    a.add(1.5, 1.5, 1.5, 1.0, 0, 0, 0, 0, 0, 1.0);
    b.add(1.5, 1.5, 1.5, 3.0, 0, 0, 0, 0, 0, 1.0);
    // Both samples in one temperature block: the spread of 1 and 3 (unbiased: 2) counts.
    measure::FieldAccumulator f(ch, 1.0, 1, 2);
    f.add_sample(a);
    f.add_sample(b);
    const auto m = f.maps();
    const std::size_t bin = 1 * m.ny + 1;
    EXPECT_NEAR(m.bins.vx[bin], 2.0, 1e-15);
    EXPECT_NEAR(m.bins.T[bin], 2.0 / 3.0, 1e-15);
    EXPECT_NEAR(m.bins.nu[bin], std::numbers::pi / 6 / 4.0, 1e-15);
    // In blocks of one sample each, a lone grain tells nothing of a spread: T = 0, not the
    // swing of its velocity from one block to the next.
    measure::FieldAccumulator g(ch, 1.0, 1, 1);
    g.add_sample(a);
    g.add_sample(b);
    EXPECT_EQ(g.maps().bins.T[bin], 0.0);
    EXPECT_NEAR(g.maps().bins.vx[bin], 2.0, 1e-15);
}

namespace {
// Grains at uniform random positions in the channel's lower `height`.
core::Particles random_grains(const core::Channel& ch, int n, double height, setup::Random& rng) {
    core::Particles p;
    for (int i = 0; i < n; ++i)
        p.add(ch.length * rng.uniform(), 0.5 + (ch.width - 1.0) * rng.uniform(),
              0.5 + (height - 1.0) * rng.uniform(), 0, 0, 0, 0, 0, 0, 1.0);
    return p;
}
} // namespace

TEST(Fields, ShearedPackingWithoutAgitationHasNoTemperature) {
    // v_x = g_z z + g_y y, v_z = g_y' y: a mean flow sheared across every bin, no agitation.
    // T about each bin's mean alone would be (g_z^2 + g_y^2 + g_y'^2) / 36 = 0.36 here; the
    // local fit removes it to round-off, in the maps and in the centre profile.
    core::Channel ch{10.0, 12.0, false};
    setup::Random rng(3);
    measure::FieldAccumulator f(ch, 1.0, 2, 4);
    const double gz = 3.0, gy = 1.5, gyz = 1.0;
    for (int sample = 0; sample < 6; ++sample) {
        core::Particles p = random_grains(ch, 6000, 6.0, rng);
        for (std::size_t i = 0; i < p.size(); ++i) {
            p.vx[i] = 10.0 + gz * p.z[i] + gy * p.y[i];
            p.vz[i] = gyz * p.y[i];
        }
        f.add_sample(p);
    }
    const auto m = f.maps();
    double t_max = 0, nu_min = 1;
    for (std::size_t iz = 1; iz < 5; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy) {
            t_max = std::max(t_max, m.bins.T[iz * m.ny + iy]);
            nu_min = std::min(nu_min, nu_at(m, iy, iz));
        }
    EXPECT_GT(nu_min, 0.2); // dense enough for the gradient fit everywhere
    EXPECT_LT(t_max, 1e-9);
    const auto pr = f.profile();
    for (std::size_t iz = 1; iz < 5; ++iz) EXPECT_LT(pr.bins.T[iz], 1e-9) << iz;
}

TEST(Fields, SwingingBlockGivesItsAgitationNotItsSwing) {
    // A packing whose mean velocity swings sideways, v_y = A sin(2 pi t / P), with Gaussian
    // agitation of T0 per component, sampled every 0.5 in blocks of 10 samples (5 time
    // units). About the window's mean the swing would add A^2 / 6 = 0.167; within a block it
    // varies by at most 2 pi 5 A / P, adding at most (2 pi 5 A / P)^2 / 36 = 2.7e-3 to T
    // (its mean over the blocks is half that).
    core::Channel ch{10.0, 8.0, true};
    setup::Random rng(5);
    const double T0 = 0.01, A = 1.0, P = 100.0;
    measure::FieldAccumulator f(ch, 1.0, 1, 10);
    const core::Particles base = random_grains(ch, 2000, 5.0, rng);
    for (int sample = 0; sample < 400; ++sample) {
        core::Particles p = base;
        const double swing = A * std::sin(2 * std::numbers::pi * 0.5 * sample / P);
        for (std::size_t i = 0; i < p.size(); ++i) {
            p.vx[i] = 5.0 + std::sqrt(T0) * rng.normal();
            p.vy[i] = swing + std::sqrt(T0) * rng.normal();
            p.vz[i] = std::sqrt(T0) * rng.normal();
        }
        f.add_sample(p);
    }
    const auto m = f.maps();
    for (std::size_t iz = 1; iz < 4; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy) {
            const double T = m.bins.T[iz * m.ny + iy];
            // Statistical error of T over ~2e4 grain-samples a bin: T0 sqrt(2/3/2e4) = 6e-5.
            EXPECT_GT(T, T0 - 5e-4) << iy << " " << iz;
            EXPECT_LT(T, T0 + 2.7e-3) << iy << " " << iz;
        }
}

TEST(Fields, DiluteBinsAreNotBiasedByHoldingFewGrains) {
    // A gas of ~0.5 grains a bin a sample, at rest on average with T0 per component, in
    // blocks of 4 samples (2 grains' worth a bin: the mean is fitted from the grains
    // themselves). The unbiased estimate keeps T0 on average over the bins; the plain
    // variance about the block's mean would give T0 (1 - 1/n) ~ T0 / 2.
    core::Channel ch{4.0, 20.0, true};
    setup::Random rng(9);
    const double T0 = 2.0;
    measure::FieldAccumulator f(ch, 1.0, 1, 4);
    for (int sample = 0; sample < 4000; ++sample) {
        core::Particles p = random_grains(ch, 60, 6.0, rng);
        for (std::size_t i = 0; i < p.size(); ++i) {
            p.vx[i] = 3.0 + std::sqrt(T0) * rng.normal();
            p.vy[i] = std::sqrt(T0) * rng.normal();
            p.vz[i] = std::sqrt(T0) * rng.normal();
        }
        f.add_sample(p);
    }
    const auto m = f.maps();
    double sum = 0;
    int bins = 0;
    for (std::size_t iz = 1; iz < 4; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy) {
            sum += m.bins.T[iz * m.ny + iy];
            ++bins;
        }
    // ~2000 grain-samples a bin, 60 bins: the mean's error is about T0 sqrt(2/3/1.2e5) = 5e-3.
    EXPECT_NEAR(sum / bins, T0, 0.03);
}

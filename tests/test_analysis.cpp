// Fits and statistics on synthetic data with known answers.
#include "analysis/atmosphere.hpp"
#include "analysis/blocking.hpp"
#include "analysis/saturation_fit.hpp"
#include "analysis/steady_state.hpp"
#include "setup/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace chuteflow;

TEST(SaturationFit, RecoversKnownParametersFromNoisyData) {
    setup::Random rng(3);
    const double vl = 40.0, v0 = 2.0, tau = 150.0, noise = 0.3;
    std::vector<double> t, v;
    for (int k = 0; k <= 2000; ++k) {
        t.push_back(k * 0.5);
        v.push_back(vl - (vl - v0) * std::exp(-t.back() / tau) + noise * rng.normal());
    }
    const auto fit = analysis::fit_saturation(t, v);
    ASSERT_TRUE(fit.converged);
    // Within three standard errors, and the errors are of the right size (not inflated).
    EXPECT_NEAR(fit.v_limit, vl, 3 * fit.v_limit_err);
    EXPECT_NEAR(fit.v_initial, v0, 3 * fit.v_initial_err);
    EXPECT_NEAR(fit.tau, tau, 3 * fit.tau_err);
    EXPECT_LT(fit.tau_err, 0.02 * tau);
    EXPECT_NEAR(fit.residual_rms, noise, 0.05 * noise);
}

TEST(Blocking, WhiteNoiseGivesSigmaOverRootN) {
    setup::Random rng(5);
    std::vector<double> x(4096);
    for (double& v : x) v = 1.0 + 2.0 * rng.normal();
    const auto e = analysis::mean_with_error(x);
    EXPECT_NEAR(e.error, 2.0 / 64.0, 0.25 * 2.0 / 64.0);
    EXPECT_NEAR(e.value, 1.0, 4 * e.error);
}

TEST(Blocking, CorrelatedNoiseGivesTheLargerTrueError) {
    // AR(1) with phi = 0.9: the error of the mean is sqrt((1 + phi) / (1 - phi)) = 4.36
    // times the naive one.
    setup::Random rng(6);
    const double phi = 0.9;
    std::vector<double> x(1 << 15);
    double v = 0;
    for (double& s : x) s = v = phi * v + std::sqrt(1 - phi * phi) * rng.normal();
    const double naive = 1.0 / std::sqrt(static_cast<double>(x.size()));
    const double expected = naive * std::sqrt((1 + phi) / (1 - phi));
    EXPECT_NEAR(analysis::block_standard_error(x), expected, 0.2 * expected);
}

TEST(Blocking, RatioOfMeansErrorByTheDeltaMethod) {
    setup::Random rng(8);
    std::vector<double> a(4096), b(4096);
    for (std::size_t k = 0; k < a.size(); ++k) {
        a[k] = 3.0 + 0.1 * rng.normal();
        b[k] = 2.0 + 0.1 * rng.normal();
    }
    const auto r = analysis::function_of_means({a, b}, [](const auto& m) { return m[0] / m[1]; });
    // Independent: var(a/b) = (0.1/2)^2 + (3 * 0.1 / 4)^2, over n.
    const double expected = std::sqrt(0.0025 + 0.005625) / 64.0;
    EXPECT_NEAR(r.value, 1.5, 4 * expected);
    EXPECT_NEAR(r.error, expected, 0.25 * expected);
}

TEST(SteadyState, FluctuatingPlateauIsSteadyAndARampIsNot) {
    setup::Random rng(9);
    std::vector<double> flat(500), ramp(500);
    for (std::size_t k = 0; k < flat.size(); ++k) {
        flat[k] = 1000.0 + 50.0 * rng.normal();
        ramp[k] = 1000.0 + 2.0 * k + 50.0 * rng.normal();
    }
    EXPECT_TRUE(analysis::kinetic_energy_steady(flat).steady);
    EXPECT_FALSE(analysis::kinetic_energy_steady(ramp).steady);
    EXPECT_FALSE(analysis::kinetic_energy_steady(std::vector<double>(10, 1.0)).steady); // too short
}

TEST(Atmosphere, ScaleHeightOfAnExponentialAboveALiftedCore) {
    std::vector<double> z, nu;
    for (int k = 0; k < 80; ++k) {
        z.push_back(k + 0.5);
        const double zz = z.back();
        // Basal gas (0.15), a core at 0.55 between z = 4 and 8, then exp(-(z - 8)/6).
        nu.push_back(zz < 4 ? 0.15 : zz < 8 ? 0.55 : 0.55 * std::exp(-(zz - 8) / 6.0));
    }
    const auto s = analysis::analyse_profile(z, nu);
    EXPECT_TRUE(s.dense_core);
    EXPECT_NEAR(s.core_nu_max, 0.55, 1e-12);
    EXPECT_NEAR(s.basal_nu_min, 0.15, 1e-12);
    EXPECT_NEAR(s.scale_height, 6.0, 1e-9);
}

TEST(Atmosphere, DenseBedOnTheBaseHasNoLiftedCore) {
    std::vector<double> z, nu;
    for (int k = 0; k < 20; ++k) {
        z.push_back(k + 0.5);
        nu.push_back(k < 6 ? 0.58 : 0.58 * std::exp(-(k - 6.0)));
    }
    const auto s = analysis::analyse_profile(z, nu);
    EXPECT_FALSE(s.dense_core);
    EXPECT_TRUE(std::isnan(s.scale_height));
}

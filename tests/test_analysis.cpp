// Fits and statistics on synthetic data with known answers.
#include "analysis/atmosphere.hpp"
#include "analysis/blocking.hpp"
#include "analysis/saturation_fit.hpp"
#include "analysis/scaling.hpp"
#include "analysis/steady_state.hpp"
#include "analysis/summary.hpp"
#include "setup/random.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include <cmath>
#include <numbers>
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

// run.stop_when_steady on a synthetic saturation from rest, as a sweep point meets it: the
// kinetic energy of V(t) = V_L tanh(t / tau) (KE ~ V^2) with 1 % noise, sampled every 0.5,
// tested every 5 as the run does, with the paper's 500 window. The first time the test
// passes, t_s, the energy has saturated: the window [t_s, t_s + 500] the run then averages
// holds a mean within 0.5 % of the saturated energy; and it passes within 500 + 5 tau of the
// start (not long after). A ramp that never saturates never passes (the point runs to its
// cap, run.duration). first_steady_time, read off the whole series afterwards, finds the
// time the run's test found as it went.
TEST(SteadyState, AStopWhenSteadyRunAveragesOnlyTheSaturatedFlow) {
    for (const double tau : {30.0, 100.0, 200.0}) {
        setup::Random rng(static_cast<std::uint64_t>(tau));
        std::vector<double> t, ke, vx;
        double t_s = -1;
        for (int k = 0; k <= 8000; ++k) {
            t.push_back(0.5 * k);
            const double v = std::tanh(t.back() / tau);
            ke.push_back(v * v * (1.0 + 0.01 * rng.normal()));
            vx.push_back(v);
            if (t_s < 0 && k % 10 == 0 && analysis::steady_over_last({t, ke, vx, 1}, 500.0))
                t_s = t.back();
        }
        ASSERT_GT(t_s, 0.0) << tau;
        EXPECT_EQ(analysis::first_steady_time({t, ke, vx, 1}, 500.0), t_s) << tau;
        double mean = 0;
        for (double s = t_s; s <= t_s + 500.0; s += 0.5) {
            const double v = std::tanh(s / tau);
            mean += v * v / 1001.0;
        }
        std::cout << "tau " << tau << ": steady at t = " << t_s << ", the window's mean energy "
                  << mean << " of the saturated\n";
        EXPECT_GT(mean, 0.995) << tau;
        EXPECT_LT(t_s, 500.0 + 5.0 * tau) << tau;
    }
    std::vector<double> t, ramp;
    for (int k = 0; k <= 4000; ++k) {
        t.push_back(0.5 * k);
        ramp.push_back(1.0 + 0.001 * t.back());
        EXPECT_FALSE(k % 10 == 0 && analysis::steady_over_last({t, ramp, ramp, 1}, 500.0))
            << t.back();
    }
    EXPECT_TRUE(std::isnan(analysis::first_steady_time({t, ramp, ramp, 1}, 500.0)));
}

// A bed of 1000 grains coming to rest: its speed decays as exp(-t/3) from 10 and its
// energy, 500 v^2 (1 + a vibration's 1e-8 mgD a grain, never decaying), by orders of
// magnitude, so the halves of a window never agree (tested every 10 samples, as a run
// does). It is at rest once, over kRestWindow, every sample's energy is below
// kRestEnergyPerGrain a grain and the centre of mass moved less than kRestDisplacement:
// run.stop_when_steady passes then, long before a field window exists. Not at rest: a bed
// creeping at 1e-4 sqrt(gD) with no energy to speak of (5e-3 D over the window), one
// whose energy is a vibration's but 10x kRestEnergyPerGrain, and one whose energy dips
// below the bound for less than kRestWindow.
TEST(SteadyState, ABedComingToRestPassesOnceAtRestForTheRestWindow) {
    constexpr std::size_t grains = 1000;
    std::vector<double> t, vx, ke, creep_vx, creep_ke, hot_ke, dip_ke;
    double t_rest = -1;
    const auto series = [&](const std::vector<double>& e, const std::vector<double>& v) {
        return analysis::EnergySeries{t, e, v, grains};
    };
    for (int k = 0; k <= 4000; ++k) {
        t.push_back(0.5 * k);
        const double v = 10.0 * std::exp(-t.back() / 3.0);
        vx.push_back(v);
        ke.push_back(0.5 * grains * v * v + 1e-8 * grains);
        creep_vx.push_back(1e-4);
        creep_ke.push_back(1e-8 * grains);
        hot_ke.push_back(1e-5 * grains);
        dip_ke.push_back(t.back() >= 100.0 && t.back() < 140.0 ? 0.0 : 1.0 * grains);
        if (t_rest < 0 && k % 10 == 0 && analysis::steady_over_last(series(ke, vx), 500.0))
            t_rest = t.back();
        EXPECT_FALSE(analysis::at_rest_over_last(series(creep_ke, creep_vx))) << t.back();
        EXPECT_FALSE(analysis::at_rest_over_last(series(hot_ke, std::vector<double>(t.size()))))
            << t.back();
        EXPECT_FALSE(analysis::at_rest_over_last(series(dip_ke, std::vector<double>(t.size()))))
            << t.back();
    }
    // The energy per grain is below 1e-6 from v^2 / 2 < 1e-6 - 1e-8, t = 3 ln(10 / 1.407e-3)
    // = 26.6 on, so over all of [t - 50, t] from t = 76.6; the centre of mass moves less
    // than 1e-3 over [t - 50, t] once 3 (v(t - 50) - v(t)) < 1e-3, t = 50 + 3 ln(3e4) = 80.9:
    // the later one decides, then the first test at a multiple of 5.
    EXPECT_EQ(t_rest, 85.0);
    EXPECT_TRUE(analysis::at_rest_over_last(series(ke, vx)));
    EXPECT_EQ(analysis::first_steady_time(series(ke, vx), 500.0), t_rest);
    // The creep's energy is steady: it passes by its halves once a window of it exists.
    EXPECT_EQ(analysis::first_steady_time(series(creep_ke, creep_vx), 500.0), 500.0);
}

// summary.json's `steady` for a window at rest: a bed's vibration decaying as exp(-t/200)
// from 1e-8 mgD a grain fails the halves' test (the second half's mean is e^-1.25 of the
// first's) but the bed is at rest through the window [500, 1000]. Not at rest through it,
// though at rest over its last kRestWindow: a creep at 3e-5 sqrt(gD) until t = 900 (1.2e-2 D
// over the window, above 1e-3 D per 50), and one sample at 10x kRestEnergyPerGrain at 600.
TEST(SteadyState, AWindowAtRestIsSteadyThoughItsVibrationDecays) {
    constexpr std::size_t grains = 1000;
    std::vector<double> t, ke, still, creep, spike;
    for (int k = 0; k <= 2000; ++k) {
        t.push_back(0.5 * k);
        ke.push_back(1e-8 * grains * std::exp(-t.back() / 200.0));
        still.push_back(0.0);
        creep.push_back(t.back() < 900.0 ? 3e-5 : 0.0);
        spike.push_back(t.back() == 600.0 ? 1e-5 * grains : ke.back());
    }
    const std::size_t window = 1000; // t = 500
    ASSERT_EQ(t[window], 500.0);
    EXPECT_FALSE(
        analysis::kinetic_energy_steady(std::span<const double>(ke).subspan(window)).steady);
    EXPECT_TRUE(analysis::at_rest_through({t, ke, still, grains}, window));
    EXPECT_TRUE(analysis::at_rest_over_last({t, ke, creep, grains}));
    EXPECT_FALSE(analysis::at_rest_through({t, ke, creep, grains}, window));
    EXPECT_TRUE(analysis::at_rest_over_last({t, spike, still, grains}));
    EXPECT_FALSE(analysis::at_rest_through({t, spike, still, grains}, window));
    // A window shorter than kRestWindow is at rest when the last kRestWindow is.
    EXPECT_TRUE(analysis::at_rest_through({t, ke, creep, grains}, 1960));
}

TEST(Atmosphere, ScaleHeightOfAnExponentialAboveALiftedCore) {
    std::vector<double> z, nu;
    for (int k = 0; k < 80; ++k) {
        z.push_back(k + 0.5);
        const double zz = z.back();
        // Basal gas (0.15), a core at 0.55 between z = 4 and 8, then exp(-(z - 8)/6).
        nu.push_back(zz < 4 ? 0.15 : zz < 8 ? 0.55 : 0.55 * std::exp(-(zz - 8) / 6.0));
    }
    const auto s = analysis::analyze_profile(z, nu);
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
    const auto s = analysis::analyze_profile(z, nu);
    EXPECT_FALSE(s.dense_core);
    EXPECT_TRUE(std::isnan(s.scale_height));
}

// A synthetic sweep that obeys V_L = H^alpha (A sin theta + B) with noise, and supported
// points on C_M = a tan theta + b(H), one slope for all holdups and an intercept rising
// with H (as the paper's Fig. 4b).
TEST(Scaling, RecoversTheScalingLawAndTheCentreOfMassLine) {
    setup::Random rng(11);
    const double alpha = 0.3, A = 122.0, B = -37.0, a = 57.0;
    const auto b = [](double h) { return -12.0 + 1.5 * h; };
    std::vector<analysis::ScalingPoint> points;
    for (double theta : {32.0, 36.0, 40.0, 44.0, 48.0})
        for (double h : {3.0, 5.0, 8.0, 12.0}) {
            analysis::ScalingPoint p;
            p.angle_deg = theta;
            p.mass_holdup = h;
            const double s = std::sin(theta * std::numbers::pi / 180);
            p.v_limit = std::pow(h, alpha) * (A * s + B) + 0.5 * rng.normal();
            p.tau = 100;
            p.run_time = 2000;
            p.fit_converged = true;
            p.supported = theta >= 40;
            p.com_z = a * std::tan(theta * std::numbers::pi / 180) + b(h) + 0.2 * rng.normal();
            points.push_back(p);
        }
    points.push_back(points.front());
    points.back().run_time = 250; // shorter than 3 tau: left out
    points.back().v_limit = 1e3;
    const auto s = analysis::analyze_scaling(points, 68.0, 0.596);
    EXPECT_EQ(s.velocity_points, 20u);
    EXPECT_EQ(s.supported_points, 12u);
    ASSERT_TRUE(s.velocity.converged);
    EXPECT_NEAR(s.velocity.params[0], alpha, 3 * s.velocity.errors[0]);
    EXPECT_NEAR(s.velocity.params[1], A, 3 * s.velocity.errors[1]);
    EXPECT_NEAR(s.velocity.params[2], B, 3 * s.velocity.errors[2]);
    EXPECT_LT(s.velocity.errors[0], 0.02);
    ASSERT_TRUE(s.com_line.converged);
    EXPECT_NEAR(s.com_line.params[0], a, 3 * s.com_line.errors[0]);
    ASSERT_EQ(s.intercepts.size(), 4u);
    for (const auto& i : s.intercepts) {
        EXPECT_EQ(i.points, 3u);
        EXPECT_NEAR(i.b, b(i.mass_holdup), 3 * i.b_err) << i.mass_holdup;
    }
    // One line through all holdups would miss: its slope absorbs nothing of b(H) here (the
    // same angles at every holdup), but its residuals hold b's spread of 13.5.
    EXPECT_LT(s.com_line.residual_rms, 0.4);
    EXPECT_EQ(s.velocity_exclusion.back().rfind("not saturated", 0), 0u)
        << s.velocity_exclusion.back();
    EXPECT_NEAR(s.expected_com_slope, 68.0 / (2 * 0.596), 1e-12);
    // With alpha fixed at 1/4 the misfit of the true 0.3 shows in the residuals.
    EXPECT_GT(s.velocity_quarter.residual_rms, 2 * s.velocity.residual_rms);
}

TEST(Scaling, PointsThatDoNotFlowOrLieBelowTheAngleRangeAreLeftOutWithTheirReason) {
    // The law at W = 68 with low-angle points far below it (slow dense flows): inside the
    // range they would drag A and B; the default range [20, 90] leaves them out.
    std::vector<analysis::ScalingPoint> points;
    for (double theta : {10.0, 14.0, 18.0, 24.0, 30.0, 36.0, 42.0, 48.0}) {
        analysis::ScalingPoint p;
        p.angle_deg = theta;
        p.mass_holdup = 4.0;
        p.v_limit = theta < 20 ? 0.5
                               : std::pow(4.0, 0.25) *
                                     (122 * std::sin(theta * std::numbers::pi / 180) - 37);
        p.tau = 50;
        p.run_time = 1000;
        p.fit_converged = true;
        points.push_back(p);
    }
    points.push_back(points.back());
    points.back().v_limit = -2.0; // fitted but not flowing
    const auto s = analysis::analyze_scaling(points, 68.0, 0.596);
    EXPECT_EQ(s.velocity_points, 5u);
    EXPECT_EQ(s.velocity_exclusion[0], "angle outside [20, 90] deg");
    EXPECT_EQ(s.velocity_exclusion[3], "");
    EXPECT_EQ(s.velocity_exclusion.back(), "does not flow (V_L <= 0)");
    ASSERT_TRUE(s.velocity_quarter.converged);
    EXPECT_NEAR(s.velocity_quarter.params[0], 122, 1e-6);
    EXPECT_NEAR(s.velocity_quarter.params[1], -37, 1e-6);
    // A declared range of [10, 90] takes them in, and B moves far from -37.
    const auto wide = analysis::analyze_scaling(points, 68.0, 0.596, {10.0, 90.0});
    EXPECT_EQ(wide.velocity_points, 8u);
    EXPECT_GT(std::abs(wide.velocity_quarter.params[1] + 37), 5.0);
}

TEST(Scaling, OneHoldupCannotDetermineAlpha) {
    std::vector<analysis::ScalingPoint> points;
    for (double theta : {30.0, 35.0, 40.0, 45.0}) {
        analysis::ScalingPoint p{
            theta,
            5.0,
            std::pow(5.0, 0.25) * (122 * std::sin(theta * std::numbers::pi / 180) - 37),
            50,
            500,
            true,
            0,
            false};
        points.push_back(p);
    }
    const auto s = analysis::analyze_scaling(points, 68.0, 0.596);
    EXPECT_FALSE(s.alpha_determined);
    EXPECT_FALSE(s.velocity.converged);
    ASSERT_TRUE(s.velocity_quarter.converged);
    EXPECT_NEAR(s.velocity_quarter.params[0], 122, 1e-6);
    EXPECT_NEAR(s.velocity_quarter.params[1], -37, 1e-6);
    EXPECT_EQ(s.supported_points, 0u);
}

// A time series whose vx_mean is `v(t)`, every other column constant.
analysis::Columns series(double duration, double (*v)(double)) {
    analysis::Columns c;
    for (const char* name :
         {"t", "vx_mean", "kinetic_energy", "com_z", "median_z", "com_y", "base_fx", "base_fy",
          "base_fz", "walls_fx", "walls_fy", "walls_fz", "walls_fn"})
        c[name];
    setup::Random rng(2);
    for (double t = 0; t <= duration + 1e-9; t += 0.5) {
        c["t"].push_back(t);
        c["vx_mean"].push_back(v(t) + 0.05 * rng.normal());
        c["kinetic_energy"].push_back(1e6 + 1e3 * rng.normal());
        for (const char* name : {"com_z", "median_z", "com_y", "base_fx", "base_fy", "walls_fx",
                                 "walls_fy", "walls_fz", "walls_fn"})
            c[name].push_back(1.0);
        c["base_fz"].push_back(-1e4);
    }
    return c;
}

TEST(Summary, SaturationIsSeenOnlyWhenTauLiesWithinTheRun) {
    // From rest to V_L = 40 with tau = 130 over 1000: seen. Starting steady (a run from a
    // developed state) with a slight drift: the fit's "V_L" would be an extrapolation of the
    // drift, far beyond the data; it is not reported.
    const auto rising = series(1000, [](double t) { return 40.0 * (1 - std::exp(-t / 130.0)); });
    analysis::SummaryInputs in;
    in.grains = 100;
    in.field_window = 500;
    in.timeseries = &rising;
    const auto a = analysis::summarize(in);
    EXPECT_TRUE(a.saturation_seen);
    EXPECT_NEAR(a.fit.v_limit, 40.0, 0.05);
    const auto flat = series(150, [](double t) { return 40.7 + 2e-4 * t; });
    in.timeseries = &flat;
    const auto b = analysis::summarize(in);
    EXPECT_FALSE(b.saturation_seen);
}

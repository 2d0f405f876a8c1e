// The regime classifier on synthetic (y, z) maps that have, or lack, each feature.
#include "analysis/atmosphere.hpp"
#include "analysis/oscillation.hpp"
#include "analysis/regime.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <vector>

using namespace chuteflow;

namespace {

constexpr double kW = 40.0, kTop = 16.0, kPi = std::numbers::pi;

// A map of volume fraction nu(y, z) carrying the secondary flow of stream function
// psi(y, z): nu v_y = d psi / dz, nu v_z = -d psi / dy (derivatives taken numerically).
analysis::FieldMaps make_maps(const std::function<double(double, double)>& nu,
                              const std::function<double(double, double)>& psi = nullptr,
                              double bin = 0.25) {
    analysis::FieldMaps m;
    m.bin_y = m.bin_z = bin;
    m.ny = static_cast<std::size_t>(kW / bin);
    m.nz = static_cast<std::size_t>(kTop / bin);
    auto& b = m.bins;
    for (auto* v : {&b.nu, &b.vx, &b.vy, &b.vz, &b.T}) v->assign(m.ny * m.nz, 0.0);
    const double h = 1e-4;
    for (std::size_t iz = 0; iz < m.nz; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy) {
            const double y = (iy + 0.5) * bin, z = (iz + 0.5) * bin;
            const std::size_t k = iz * m.ny + iy;
            b.nu[k] = nu(y, z);
            b.vx[k] = 10.0;
            if (psi && b.nu[k] > 0) {
                b.vy[k] = (psi(y, z + h) - psi(y, z - h)) / (2 * h) / b.nu[k];
                b.vz[k] = -(psi(y + h, z) - psi(y - h, z)) / (2 * h) / b.nu[k];
            }
        }
    return m;
}

double slab(double, double z) {
    return z < 6.0 ? 0.55 : 0.0;
}

// Counter-rotating rolls filling the slab: `rows` rows, two rolls each.
std::function<double(double, double)> rolls(int rows, double amplitude) {
    return [=](double y, double z) {
        return z < 6.0 ? amplitude * std::sin(2 * kPi * y / kW) * std::sin(rows * kPi * z / 6.0)
                       : 0.0;
    };
}

// A dense core (nu 0.6, 2 <= z <= 7) over a basal gas, with gas layers at both walls and an
// exponential atmosphere; `shift` moves the core towards y = W.
std::function<double(double, double)> core(double shift) {
    return [=](double y, double z) {
        const bool inside = y > 6.0 + shift && y < kW - 6.0 + shift;
        if (z < 2.0) return 0.08;
        if (z <= 7.0) return inside ? 0.6 : 0.05;
        return (inside ? 0.6 : 0.05) * std::exp(-(z - 7.0) / 2.0);
    };
}

// Layers at the base (nu oscillating with period 0.9 D, contrast 0.3 / 0.8 as measured in
// an ordered bed of the reduced sweep) under a slab.
double layered(double y, double z) {
    if (z < 4.1) return 0.65 + 0.15 * std::cos(2 * kPi * (z - 0.45) / 0.9);
    return slab(y, z);
}

// The layering a flat base imposes on a disordered dense flow: dying out within 2 layers.
double wall_layering(double, double z) {
    if (z >= 6.0) return 0.0;
    return 0.5 + 0.25 * std::exp(-z / 0.6) * std::cos(2 * kPi * (z - 0.45) / 0.9);
}

// The maps' streamwise velocity sheared across the height (v_x = 2 + 2 z), as a flow over a
// base is; make_maps gives a uniform 10 (a block sliding rigidly).
analysis::FieldMaps sheared(analysis::FieldMaps m) {
    for (std::size_t iz = 0; iz < m.nz; ++iz)
        for (std::size_t iy = 0; iy < m.ny; ++iy) m.bins.vx[iz * m.ny + iy] = 2.0 + 2.0 * m.z(iz);
    return m;
}

analysis::Regime classify(const analysis::FieldMaps& m, std::vector<double> com_y = {},
                          double mean_vx = 10.0, std::vector<double> energy = {}) {
    static std::vector<double> kept, kept_energy;
    kept = std::move(com_y);
    kept_energy = std::move(energy);
    analysis::RegimeInputs in;
    in.maps = &m;
    in.width = kW;
    in.mean_vx = mean_vx;
    in.com_y = kept;
    in.kinetic_energy = kept_energy;
    in.sample_interval = 0.5;
    return analysis::classify_regime(in);
}

} // namespace

TEST(Regime, StillSlabIsUnidirectional) {
    const auto m = make_maps(slab, rolls(1, 0.001)); // u_s = 0.0006: noise-level circulation
    const auto r = classify(m);
    EXPECT_EQ(r.label, "U");
    EXPECT_FALSE(r.features.secondary_flow);
    EXPECT_FALSE(r.features.core_lifted);
    EXPECT_EQ(r.features.basal_layers, 1); // one peak at most: no ordered stack
    EXPECT_FALSE(r.ambiguous);
}

TEST(Regime, OneRowOfRollsIsR) {
    // u_s = 2 * 0.8 / 3.3 = 0.48 sqrt(gD).
    const auto m = make_maps(slab, rolls(1, 0.8));
    const auto r = classify(m);
    EXPECT_EQ(r.label, "R");
    EXPECT_NEAR(r.features.secondary_speed, 2 * 0.8 / 3.3, 0.05);
    EXPECT_EQ(r.features.rolls, 2);
    EXPECT_EQ(r.features.roll_rows, 1);
}

TEST(Regime, WeakRollsBelowTheFractionOfTheMeanFlowAreNotRolls) {
    // u_s = 0.06: above the absolute floor but under 0.5 % of a mean flow of 40 (and a
    // row of rolls under a mean flow of 10).
    const auto m = make_maps(slab, rolls(1, 0.1));
    EXPECT_GT(classify(m, {}, 40.0).features.secondary_speed, analysis::kRollMinSpeed);
    EXPECT_EQ(classify(m, {}, 40.0).label, "U");
    EXPECT_EQ(classify(m, {}, 10.0).label, "R");
}

TEST(Regime, StackedRowsOfRollsAreS) {
    const auto m = make_maps(slab, rolls(2, 0.8));
    const auto r = classify(m);
    EXPECT_EQ(r.label, "S");
    EXPECT_EQ(r.features.rolls, 4);
    EXPECT_EQ(r.features.roll_rows, 2);
}

TEST(Regime, LiftedCoreBetweenGasLayersIsC) {
    const auto m = make_maps(core(0.0));
    const auto r = classify(m, std::vector<double>(100, kW / 2));
    EXPECT_EQ(r.label, "C");
    EXPECT_TRUE(r.features.core_lifted);
    EXPECT_TRUE(r.features.core_off_walls);
    EXPECT_NEAR(r.features.core_nu, 0.6, 1e-9);
    EXPECT_NEAR(r.features.basal_nu, 0.08, 1e-9);
    EXPECT_FALSE(r.features.asymmetric);
    EXPECT_FALSE(r.ambiguous);
}

TEST(Regime, CoreRestingOnTheBaseIsNotC) {
    // The same core reaching down to the base: no dilute layer under it.
    const auto m = make_maps([](double y, double z) { return z < 2.0 ? 0.6 : core(0.0)(y, z); });
    const auto r = classify(m);
    EXPECT_FALSE(r.features.core_lifted);
    EXPECT_EQ(r.label, "U");
}

TEST(Regime, ShiftedCoreIsA) {
    const auto m = make_maps(core(4.0));
    const auto r = classify(m, std::vector<double>(100, kW / 2 + 4.0));
    EXPECT_EQ(r.label, "A");
    EXPECT_NEAR(r.features.com_y_offset, 4.0, 1e-9);
    EXPECT_GT(r.features.mirror_asymmetry, analysis::kMirrorAsymmetry);
}

TEST(Regime, TheCoresOwnSwingMakesAWhereTheDilutedCentreOfMassDoesNot) {
    // The core swings by +-3 D (std 2.1 D > 0.03 W = 1.2 D), period 100; the gas around it
    // dilutes the whole mass's swing to +-0.6 D (std 0.42 D), below the bound.
    const auto m = make_maps(core(0.0));
    std::vector<double> com_y, core_y;
    for (int k = 0; k < 1000; ++k) {
        core_y.push_back(kW / 2 + 3.0 * std::sin(2 * kPi * k * 0.5 / 100.0));
        com_y.push_back(kW / 2 + 0.6 * std::sin(2 * kPi * k * 0.5 / 100.0));
    }
    analysis::RegimeInputs in;
    in.maps = &m;
    in.width = kW;
    in.mean_vx = 10.0;
    in.com_y = com_y;
    in.sample_interval = 0.5;
    const auto untracked = analysis::classify_regime(in);
    EXPECT_EQ(untracked.label, "C");
    EXPECT_FALSE(untracked.features.core_tracked);
    // ... but flagged: the centre of mass swings coherently (5 periods in the window).
    EXPECT_TRUE(untracked.ambiguous);
    EXPECT_NE(untracked.note.find("swings (period 100"), std::string::npos) << untracked.note;
    in.core_y = core_y;
    const auto r = analysis::classify_regime(in);
    EXPECT_EQ(r.label, "A");
    EXPECT_TRUE(r.features.core_tracked);
    EXPECT_NEAR(r.features.core_y_std, 3.0 / std::sqrt(2.0), 0.05);
    EXPECT_NEAR(r.features.core_swing.period, 100.0, 1.0);
    EXPECT_GT(r.features.core_swing.coherence, 0.9);
    // The paper: the average over whole cycles is symmetric.
    EXPECT_TRUE(r.features.average_symmetric);
}

TEST(Regime, APeriodicRunsSidewaysDriftIsNoRoll) {
    // A still slab sliding sideways as a whole at 0.5 sqrt(gD) (periodic y): psi of the raw
    // v_y would grow with height everywhere, one big "roll".
    auto m = make_maps(slab);
    m.periodic_y = true;
    for (std::size_t k = 0; k < m.bins.vy.size(); ++k) m.bins.vy[k] = 0.5;
    const auto r = classify(m);
    EXPECT_NEAR(r.features.drift_vy, 0.5, 1e-12);
    EXPECT_EQ(r.features.rolls, 0);
    EXPECT_EQ(r.label, "U");
    // Rolls on top of the drift are still found.
    auto rolling = make_maps(slab, rolls(1, 0.5));
    for (std::size_t k = 0; k < rolling.bins.vy.size(); ++k)
        if (rolling.bins.nu[k] > 0) rolling.bins.vy[k] += 0.5;
    EXPECT_EQ(classify(rolling).label, "R");
}

TEST(Regime, ALiftedCoreBesideAnotherDenseRegionIsNotC) {
    // core(0) with a dense patch (nu 0.5) on the base at one wall: two dense regions.
    const auto m = make_maps([](double y, double z) {
        if (y < 3.0 && z < 1.5) return 0.5;
        return core(0.0)(y, z);
    });
    const auto r = classify(m);
    EXPECT_TRUE(r.features.core_lifted);
    EXPECT_TRUE(r.features.core_off_walls);
    EXPECT_EQ(r.features.dense_regions, 2);
    EXPECT_NE(r.label, "C");
    EXPECT_NE(r.note.find("among 2 dense regions"), std::string::npos) << r.note;
}

TEST(Regime, LaterallyOscillatingCoreIsA) {
    // A symmetric average map, but com_y swings by +-3 D (std 2.1 D > 0.03 W = 1.2 D).
    const auto m = make_maps(core(0.0));
    std::vector<double> com_y;
    for (int k = 0; k < 1000; ++k) com_y.push_back(kW / 2 + 3.0 * std::sin(0.05 * k));
    const auto r = classify(m, com_y);
    EXPECT_EQ(r.label, "A");
    EXPECT_NEAR(r.features.com_y_std, 3.0 / std::sqrt(2.0), 0.1);
}

TEST(Regime, OrderedBaseUnderRollsIsB) {
    const auto m = sheared(make_maps(layered, [](double y, double z) {
        return z > 3.2 && z < 6.0
                   ? 0.5 * std::sin(2 * kPi * y / kW) * std::sin(kPi * (z - 3.2) / 2.8)
                   : 0.0;
    }));
    const auto r = classify(m);
    EXPECT_EQ(r.label, "B");
    // Five layers (peaks 0.9 D apart from 0.45, the fifth cut at 4.1); v_x = 2 + 2 z from the
    // first one's peak bin (z = 0.375) to the fifth's (3.875): 2.75 -> 9.75.
    EXPECT_EQ(r.features.basal_layers, 5);
    EXPECT_NEAR(r.features.layer_shear, 7.0 / 9.75, 1e-9);
    EXPECT_TRUE(r.features.layers_sheared);
    EXPECT_GT(r.features.rolls, 0);
    EXPECT_FALSE(r.ambiguous);
}

TEST(Regime, OrderedBaseWithoutRollsIsAmbiguousB) {
    const auto r = classify(sheared(make_maps(layered)));
    EXPECT_EQ(r.label, "B");
    EXPECT_TRUE(r.ambiguous);
    EXPECT_NE(r.note.find("without rolls"), std::string::npos);
}

TEST(Regime, OrderedLayersThatAreNotShearedAreNotB) {
    // The same layers moving as one block (v_x 10 throughout): the paper's B layers are
    // sheared.
    const auto r = classify(make_maps(layered));
    EXPECT_GE(r.features.basal_layers, 4);
    EXPECT_NEAR(r.features.layer_shear, 0.0, 1e-12);
    EXPECT_FALSE(r.features.layers_sheared);
    EXPECT_EQ(r.label, "U");
    EXPECT_NE(r.note.find("not sheared"), std::string::npos) << r.note;
}

TEST(Regime, ABedAtRestIsRestNotB) {
    // Sheared layers in the map, but the time series says nothing moved over the window.
    const auto m = sheared(make_maps(layered));
    analysis::RegimeInputs in;
    in.maps = &m;
    in.width = kW;
    in.at_rest = true;
    const auto r = analysis::classify_regime(in);
    EXPECT_EQ(r.label, "rest");
    EXPECT_FALSE(r.ambiguous);
}

TEST(Regime, TheFineBasalProfileResolvesLayersUnderCoarseMaps) {
    // Maps of 1 D cannot show layers; the run's basal profile of 0.1 D can.
    const auto coarse = make_maps(layered, nullptr, 1.0);
    analysis::Profile base;
    base.bin = 0.1;
    for (int k = 0; k < 120; ++k) {
        const double z = (k + 0.5) * base.bin;
        base.bins.nu.push_back(layered(kW / 2, z));
        base.bins.vx.push_back(2.0 + 2.0 * z);
    }
    analysis::RegimeInputs in;
    in.maps = &coarse;
    in.width = kW;
    in.mean_vx = 10.0;
    EXPECT_FALSE(analysis::classify_regime(in).features.layering_resolved);
    in.base_profile = &base;
    const auto r = analysis::classify_regime(in);
    EXPECT_TRUE(r.features.layering_resolved);
    EXPECT_GE(r.features.basal_layers, 4);
    EXPECT_EQ(r.label, "B");
}

TEST(Regime, LayeringThatDiesOutIsNotAnOrderedBase) {
    const auto r = classify(make_maps(wall_layering));
    EXPECT_TRUE(r.features.layering_resolved);
    EXPECT_LT(r.features.basal_layers, analysis::kOrderedLayers);
    EXPECT_GE(r.features.basal_layers, 1);
    EXPECT_EQ(r.label, "U");
}

TEST(Regime, LatticeScaleColumnsAreNotAnAsymmetry) {
    // An ordered packing's columns (period 1 D in y), not mirror-symmetric bin by bin.
    const auto m = make_maps([](double y, double z) {
        return z < 6.0 ? 0.6 + 0.2 * std::sin(2 * kPi * (y - 0.3)) : 0.0;
    });
    const auto r = classify(m, std::vector<double>(100, kW / 2));
    EXPECT_LT(r.features.mirror_asymmetry, 0.02);
    EXPECT_FALSE(r.features.asymmetric);
}

TEST(Regime, CoarseBinsCannotResolveLayers) {
    const auto r = classify(make_maps(layered, nullptr, 1.0));
    EXPECT_FALSE(r.features.layering_resolved);
    EXPECT_EQ(r.label, "U");
}

TEST(Regime, AsymmetryWithoutCoreIsFlaggedAmbiguous) {
    const auto r = classify(make_maps(slab), std::vector<double>(100, kW / 2 + 3.0));
    EXPECT_EQ(r.label, "U");
    EXPECT_TRUE(r.features.asymmetric);
    EXPECT_TRUE(r.ambiguous);
}

TEST(Regime, NoMapsIsAnError) {
    EXPECT_THROW(analysis::classify_regime({}), std::invalid_argument);
}

TEST(Regime, GasWithoutADenseRegionIsG) {
    // The core evaporated: nu at most 0.2 anywhere, decaying with height (the paper's
    // gradual transition to granular gas at large angles).
    const auto m = make_maps([](double, double z) { return 0.2 * std::exp(-z / 6.0); });
    const auto r = classify(m);
    EXPECT_EQ(r.label, "G");
    EXPECT_FALSE(r.features.dense_region);
    EXPECT_EQ(r.features.dense_regions, 0);
}

TEST(Regime, LiftedCoreTouchingAWallIsNotSupported) {
    // The core of `core(0)` widened to the left wall: no gas between it and that wall.
    const auto m = make_maps([](double y, double z) {
        const bool inside = y < kW - 6.0;
        if (z < 2.0) return 0.08;
        if (z <= 7.0) return inside ? 0.6 : 0.05;
        return (inside ? 0.6 : 0.05) * std::exp(-(z - 7.0) / 2.0);
    });
    const auto r = classify(m);
    EXPECT_TRUE(r.features.core_lifted);
    EXPECT_FALSE(r.features.core_off_walls);
    EXPECT_EQ(r.label, "U");
    EXPECT_TRUE(r.ambiguous);
    EXPECT_NE(r.note.find("touches a side wall"), std::string::npos) << r.note;
}

TEST(Regime, TheCoreIsTheConnectedRegionHoldingTheMaximum) {
    // Two dense zones against the walls (0.60 on the left, 0.58 on the right) with gas
    // between them: the centroid of both would put a "core" at W/2 where nu is 0.05; the
    // core is the left zone, which touches its wall, so the flow is not supported.
    const auto m = make_maps([](double y, double z) {
        if (z < 2.0 || z > 7.0) return 0.05;
        if (y < 8.0) return 0.60;
        if (y > kW - 8.0) return 0.58;
        return 0.05;
    });
    const auto r = classify(m);
    EXPECT_LT(r.features.core_y, 8.0);
    EXPECT_EQ(r.features.dense_regions, 2);
    EXPECT_EQ(r.label, "U");
}

TEST(Oscillation, PeriodAndAmplitudeOfASineAndNoneForNoise) {
    std::vector<double> sine, noise;
    unsigned state = 1;
    for (int k = 0; k < 1000; ++k) {
        sine.push_back(100.0 + 5.0 * std::sin(2 * kPi * k * 0.5 / 40.0)); // period 40
        state = state * 1664525u + 1013904223u;
        noise.push_back(100.0 + (state >> 8) * 1e-6);
    }
    const auto s = analysis::measure_oscillation(sine, 0.5);
    EXPECT_NEAR(s.period, 40.0, 0.5);
    EXPECT_NEAR(s.amplitude, 5.0 / std::sqrt(2.0), 1e-2);
    EXPECT_NEAR(s.relative, 5.0 / std::sqrt(2.0) / 100.0, 1e-4);
    EXPECT_GT(s.coherence, 0.9);
    EXPECT_LT(analysis::measure_oscillation(noise, 0.5).coherence, 0.2);
    // A saturating transient (the window started too early) is a drift, not an oscillation:
    // about its line it varies by a few per cent of the mean, not by its 20 % rise.
    std::vector<double> rise;
    for (int k = 0; k < 1000; ++k) rise.push_back(100.0 * (1.2 - 0.2 * std::exp(-k / 2000.0)));
    EXPECT_LT(analysis::measure_oscillation(rise, 0.5).relative, 0.01);
}

TEST(Regime, OscillatingEnergyOfASymmetricCoreIsFlagged) {
    const auto m = make_maps(core(0));
    std::vector<double> com_y(400, 20.0), energy;
    for (int k = 0; k < 400; ++k)
        energy.push_back(1e5 * (1.0 + 0.1 * std::sin(2 * kPi * k / 60.0)));
    const auto r = classify(m, com_y, 10.0, energy);
    EXPECT_EQ(r.label, "C");
    EXPECT_TRUE(r.features.energy_oscillates);
    EXPECT_NEAR(r.features.energy.period, 30.0, 0.5); // 60 samples of 0.5
    EXPECT_TRUE(r.ambiguous);
    // Steady energy: not flagged.
    const auto steady = classify(m, com_y, 10.0, std::vector<double>(400, 1e5));
    EXPECT_FALSE(steady.features.energy_oscillates);
    EXPECT_FALSE(steady.ambiguous);
}

TEST(Regime, DocsStateTheClassifiersThresholds) {
    // docs/regimes.md's table of constants is the one statement of the thresholds: every
    // constant of regime.hpp (and the dense-core level of atmosphere.hpp) with its value.
    const std::map<std::string, double> constants = {
        {"kRollMinSpeed", analysis::kRollMinSpeed},
        {"kRollMinFraction", analysis::kRollMinFraction},
        {"kRollLevel", analysis::kRollLevel},
        {"kRollMinNu", analysis::kRollMinNu},
        {"kRollMinBins", analysis::kRollMinBins},
        {"kWallGasWidth", analysis::kWallGasWidth},
        {"kAsymmetryOffset", analysis::kAsymmetryOffset},
        {"kMirrorAsymmetry", analysis::kMirrorAsymmetry},
        {"kAsymmetryScale", analysis::kAsymmetryScale},
        {"kOrderedLayers", analysis::kOrderedLayers},
        {"kLayerContrast", analysis::kLayerContrast},
        {"kMaxLayerBin", analysis::kMaxLayerBin},
        {"kEnergyOscillation", analysis::kEnergyOscillation},
        {"kOscillationCoherence", analysis::kOscillationCoherence},
        {"kDenseCore", analysis::kDenseCore},
        {"kGasFraction", analysis::kGasFraction},
        {"kLayerShear", analysis::kLayerShear},
        {"kDenseSmoothing", analysis::kDenseSmoothing},
        {"kCoreColumn", analysis::kCoreColumn},
        {"kColumnSmoothing", analysis::kColumnSmoothing},
    };
    std::ifstream in(std::string(CHUTEFLOW_SOURCE_DIR) + "/docs/regimes.md");
    ASSERT_TRUE(in) << "docs/regimes.md";
    std::stringstream text;
    text << in.rdbuf();
    const std::string doc = text.str();
    for (const auto& [name, value] : constants) {
        const std::regex row("\\| `" + name + "` \\| ([-0-9.e]+) \\|");
        std::smatch match;
        ASSERT_TRUE(std::regex_search(doc, match, row)) << name << " is not in the table";
        EXPECT_DOUBLE_EQ(std::stod(match[1].str()), value) << name;
    }
}

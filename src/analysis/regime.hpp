#pragma once
// The flow regimes of the paper's phase diagram (Fig. 5), from the (y, z) maps averaged
// over x and the field window, and the window's time series of com_y and of the kinetic
// energy:
//   U unidirectional (dense), R rolls, S superposed rolls, C dense core (supported flow),
//   A supported flow with an asymmetric (or laterally oscillating) core,
//   B basal ordered layer topped by rolls, G granular gas (no dense region at all: the
//   paper's "gradual transition to granular gas at larger angles").
// The criteria and every threshold are stated once, in docs/regimes.md, whose table of
// constants a test compares with the values below (tests/test_regime.cpp).
#include "analysis/fields.hpp"
#include "analysis/oscillation.hpp"

#include <span>
#include <string>

namespace chuteflow::analysis {

inline constexpr double kRollMinSpeed = 0.05; // sqrt(gD)
// Of the mean streamwise velocity: the default run's two rolls (examples/default.toml,
// 100 sqrt(D/g), plain in the streamlines of its report) circulate at 0.99 % of it.
inline constexpr double kRollMinFraction = 0.005;
inline constexpr double kRollLevel = 0.3;
inline constexpr double kRollMinNu = 0.1; // psi is considered where nu >= this
inline constexpr int kRollMinBins = 4;
inline constexpr double kWallGasWidth = 2.0; // D
inline constexpr double kAsymmetryOffset = 0.03;
inline constexpr double kMirrorAsymmetry = 0.1;
inline constexpr double kAsymmetryScale = 2.0; // D
inline constexpr int kOrderedLayers = 4;
inline constexpr double kLayerContrast = 0.25;
inline constexpr double kMaxLayerBin = 0.35; // D
// The kinetic energy's standard deviation over its mean beyond which a flow oscillates.
inline constexpr double kEnergyOscillation = 0.05;
// ... and the least autocorrelation at its period: an oscillation returns (a drift or noise
// of that size does not).
inline constexpr double kOscillationCoherence = 0.3;

struct RegimeInputs {
    const FieldMaps* maps = nullptr;
    double width = 0;                       // W
    double mean_vx = 0;                     // <v_x> over the window
    std::span<const double> com_y;          // the window's samples of com_y
    std::span<const double> kinetic_energy; // and of the kinetic energy
    double sample_interval = 0;             // between those samples
};

struct RegimeFeatures {
    double secondary_speed = 0; // u_s
    bool secondary_flow = false;
    int rolls = 0, roll_rows = 0;
    double core_nu = 0, core_y = 0, core_z = 0, basal_nu = 0, wall_nu = 0;
    bool dense_region = false; // some 3x3 patch of the map reaches kDenseCore
    int dense_regions = 0;     // connected regions of nu >= kDenseCore (3x3 smoothed)
    bool core_lifted = false, core_off_walls = false;
    double com_y_offset = 0, com_y_std = 0, mirror_asymmetry = 0;
    bool asymmetric = false;
    Oscillation energy, lateral; // of the kinetic energy, of com_y
    bool energy_oscillates = false;
    int basal_layers = 0;
    bool layering_resolved = false;
};

struct Regime {
    char label = 'U';
    bool ambiguous = false;
    std::string note; // why it is ambiguous (empty otherwise)
    RegimeFeatures features;
};

// Throws std::invalid_argument without maps.
Regime classify_regime(const RegimeInputs& in);

} // namespace chuteflow::analysis

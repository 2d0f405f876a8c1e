#pragma once
// The flow regimes of the paper's phase diagram (Fig. 5), from the (y, z) maps averaged
// over x and the field window, and the window's time series of com_y and of the kinetic
// energy:
//   U unidirectional (dense), R rolls, S superposed rolls, C dense core (supported flow),
//   A supported flow with an asymmetric (or laterally oscillating) core,
//   B basal ordered layer topped by rolls, G granular gas (no dense region at all: the
//   paper's "gradual transition to granular gas at larger angles"), and "rest" for a bed at
//   rest (the paper's B layers are sheared, never static).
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
inline constexpr double kMaxLayerBin = 0.25; // D
// Across the ordered layers v_x changes by at least this fraction of the top layer's: the
// layers are sheared (a block sliding rigidly on the base, or one at rest, is not).
inline constexpr double kLayerShear = 0.05;
// The dense map: nu averaged over kDenseSmoothing x kDenseSmoothing bins (one noisy bin does
// not decide).
inline constexpr int kDenseSmoothing = 3;
// The column through the core whose profile says whether the core is lifted (D wide).
inline constexpr double kCoreColumn = 2.0; // D
// That profile is smoothed over this height: the core and the basal gas are features of the
// flow's scale, not of the layering at a flat base (whose troughs would pass for gas).
inline constexpr double kColumnSmoothing = 1.0; // D
// The kinetic energy's standard deviation over its mean beyond which a flow oscillates.
inline constexpr double kEnergyOscillation = 0.05;
// ... and the least autocorrelation at its period: an oscillation returns (a drift or noise
// of that size does not).
inline constexpr double kOscillationCoherence = 0.3;

// The dense core of a map: the connected region (4-neighbour bins) of the smoothed map at
// or above kDenseCore that holds its maximum, and that region's nu-weighted centroid. Used on
// the window's mean map and on each sample's (the time series' core_y).
struct DenseCore {
    bool found = false; // some smoothed bin reaches kDenseCore
    double y = 0, z = 0, nu_max = 0;
    int regions = 0; // connected dense regions in the map
};
DenseCore find_dense_core(const FieldMaps& m);

struct RegimeInputs {
    const FieldMaps* maps = nullptr;
    double width = 0;                       // W
    double mean_vx = 0;                     // <v_x> over the window
    std::span<const double> com_y;          // the window's samples of com_y
    std::span<const double> kinetic_energy; // and of the kinetic energy
    double sample_interval = 0;             // between those samples
    // The window's samples of the dense core's lateral position (the time series' core_y);
    // empty for a run that did not record it: the whole mass's com_y stands in.
    std::span<const double> core_y;
    // The width-averaged basal profile in fine bins (base_profile.csv); null for a run that
    // did not write it: the map's own rows are used if they are fine enough.
    const Profile* base_profile = nullptr;
    bool at_rest = false; // the bed was at rest over the window (analysis::at_rest_through)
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
    // The core's own lateral position over the window (core_tracked: from core_y; else these
    // are the whole mass's com_y figures): its mean offset from W/2, its standard deviation,
    // and its swing's period and coherence.
    bool core_tracked = false;
    double core_offset = 0, core_y_std = 0;
    Oscillation core_swing;
    bool average_symmetric = false; // the window's mean map is mirror-symmetric
    bool asymmetric = false;
    Oscillation energy, lateral; // of the kinetic energy, of com_y
    bool energy_oscillates = false;
    double drift_vy = 0; // the mean lateral velocity removed before the rolls were sought
    int basal_layers = 0;
    bool layering_resolved = false;
    double layer_shear = 0; // relative change of v_x across the ordered layers
    bool layers_sheared = false;
};

struct Regime {
    std::string label = "U"; // U R S C A B G, or "rest"
    bool ambiguous = false;
    std::string note; // why it is ambiguous (empty otherwise)
    RegimeFeatures features;
};

// Throws std::invalid_argument without maps.
Regime classify_regime(const RegimeInputs& in);

} // namespace chuteflow::analysis

#pragma once
// The flow regimes of the paper's phase diagram (Fig. 5), from the (y, z) maps averaged
// over x and the field window, and the time series of the lateral centre of mass:
//   U unidirectional, R rolls, S superposed rolls, C dense core (supported flow),
//   A supported flow with an asymmetric (or laterally oscillating) core,
//   B basal ordered layer topped by rolls.
// Criteria (thresholds below, all documented in docs/regimes.md):
// - Secondary flow: the stream function psi(y, z) = int_0^z nu v_y dz' of the mass flux
//   (nu v_y = d psi/dz, nu v_z = -d psi/dy; psi = 0 on the base), taken where
//   nu >= kRollMinNu (the flow's body, not its dilute atmosphere). Its scale is the speed
//   u_s = 2 max|psi| / H (H = the column's int nu dz, the local holdup): a circulation of
//   speed u through the flow's height gives u_s ~ u. There is a secondary flow when
//   u_s >= kRollMinSpeed and u_s >= kRollMinFraction |<v_x>|. A roll is a connected region
//   (4-neighbour bins) where psi has one sign and |psi| >= kRollLevel max|psi|, holding at
//   least kRollMinBins bins. Rolls whose z extents overlap form one row; rows whose rolls
//   lie above one another are superposed.
// - Dense core: the densest spot of the map (3x3 smoothed) has nu >= kDenseCore, lies
//   above a dilute basal layer (analyse_profile on the column through it), and is
//   separated from each side wall by gas (nu within kWallGasWidth of the wall, at the
//   core's height, below half the core's).
// - Asymmetry: |<com_y> - W/2| >= kAsymmetryOffset W, or std(com_y) >= kAsymmetryOffset W
//   (a lateral oscillation), or the mirror asymmetry of the column holdups
//   m(y) = int nu dz, smoothed over kAsymmetryScale (lattice-scale columns of an ordered
//   packing are not an asymmetry): sum |m(y) - m(W-y)| / (2 sum m) >= kMirrorAsymmetry.
// - Basal order: the width-averaged nu(z) (kWallGasWidth from the walls excluded) shows
//   at least kOrderedLayers successive peaks from the base, each deeper than its next
//   trough by kLayerContrast of the peak, the first peak dense (>= kDenseCore). (A flat
//   base layers any dense flow, but in a disordered one the oscillation dies out within
//   two or three layers; an ordered zone keeps it.) Needs
//   field_bin <= kMaxLayerBin (a layer is ~0.8-1 D thick); coarser maps cannot show it.
// Label: C or A when there is a dense core, else B when the base is ordered, else S, R
// or U from the rolls. `ambiguous` is set where criteria conflict: asymmetry without a
// core, a core still touching a wall, an ordered base under a core, an ordered base
// without rolls.
#include "analysis/fields.hpp"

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

struct RegimeInputs {
    const FieldMaps* maps = nullptr;
    double width = 0;              // W
    double mean_vx = 0;            // <v_x> over the window
    std::span<const double> com_y; // the window's samples of com_y
};

struct RegimeFeatures {
    double secondary_speed = 0; // u_s
    bool secondary_flow = false;
    int rolls = 0, roll_rows = 0;
    double core_nu = 0, core_y = 0, core_z = 0, basal_nu = 0, wall_nu = 0;
    bool core_lifted = false, core_off_walls = false;
    double com_y_offset = 0, com_y_std = 0, mirror_asymmetry = 0;
    bool asymmetric = false;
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

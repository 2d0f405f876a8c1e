#pragma once
// Structure of a vertical volume-fraction profile nu(z): the dense core, the basal layer
// below it and the exponential atmosphere above it, nu ~ exp(-z / H_C) (the paper's
// supported flows).
//
// The core is the profile's maximum; a dense core "exists" when that maximum is at least
// kDenseCore and sits above a basal layer whose minimum is below kGasFraction of it (a core
// lifted over a gas). H_C is the least-squares slope of ln nu over the bins above the core where
// kAtmosphereFloor <= nu <= nu_max / 2 (at least 3 bins).
#include <span>

namespace chuteflow::analysis {

inline constexpr double kDenseCore = 0.3;
// Gas, against a dense core: nu below this fraction of the core's (under it, at the walls).
inline constexpr double kGasFraction = 0.5;
inline constexpr double kAtmosphereFloor = 1e-4;

struct ProfileStructure {
    double core_nu_max = 0, core_z = 0;
    double basal_nu_min = 0; // minimum of nu between the base's first bin and the core
    bool dense_core = false;
    double scale_height = 0, scale_height_err = 0; // H_C; NaN without a dense core
    int atmosphere_bins = 0;
};

ProfileStructure analyze_profile(std::span<const double> z, std::span<const double> nu);

} // namespace chuteflow::analysis

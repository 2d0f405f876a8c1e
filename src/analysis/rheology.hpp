#pragma once
// What a rheologist reads off the stress and velocity fields (docs/rheology.md): the pressure
// P = tr(s) / 3, the shear stress sqrt(s':s' / 2) of the deviator, the effective friction
// mu_eff = shear stress / P, the shear rate sqrt(2 D':D') of the mean velocity field (D its
// strain rate, the maps x-averaged: no x derivative) and the inertial number
// I = shear rate D / sqrt(P / rho_p) (grain diameter D = 1, rho_p = 6 / pi), all from the
// stress's symmetric part.
#include "analysis/fields.hpp"

#include <vector>

namespace chuteflow::analysis {

struct Rheology {
    // Per bin; NaN where undefined (mu_eff and I without a positive pressure, the shear
    // rate in a bin that saw no grain).
    std::vector<double> pressure, shear_stress, mu_eff, shear_rate, inertial_number;
};

// The grain density in units of m / D^3 (a grain of diameter 1 has mass 1).
inline constexpr double kGrainDensity = 1.9098593171027440; // 6 / pi

// From the maps' stress (empty if they have none) and velocity gradients in y and z
// (central differences between bins that saw grains, one-sided where a neighbour did not or
// at a wall, across the seam of a periodic width).
Rheology rheology_of(const FieldMaps& maps, bool periodic_y);
// The centre profile: gradients in z only (it is an average across its band).
Rheology rheology_of(const Profile& profile);

} // namespace chuteflow::analysis

#pragma once
// Whether the kinetic energy is steady over the averaging window.
//
// Criterion: the window's samples are split in two halves; the flow is steady when the
// means of the halves differ by less than three combined standard errors (block averaging)
// or by less than 2 % of their mean. A flow still accelerating fails both; a steady flow
// with large slow fluctuations (regime A's swinging core) passes the first.
#include <span>

namespace chuteflow::analysis {

struct SteadyState {
    bool steady = false;
    double relative_change = 0; // (second half - first half) / mean
    double change_sigma = 0;    // the change in combined standard errors
};

inline constexpr double kSteadyRelativeTolerance = 0.02;
inline constexpr double kSteadySigmas = 3.0;

// Needs at least 32 samples; fewer are never steady.
SteadyState kinetic_energy_steady(std::span<const double> kinetic_energy);

} // namespace chuteflow::analysis

#pragma once
// Whether the kinetic energy is steady over the averaging window.
//
// Criterion: the window's samples are split in two halves; the flow is steady when the
// means of the halves differ by less than three combined standard errors (block averaging)
// or by less than 2 % of their mean, or when both means are below kAtRest (grains at rest).
// A flow still accelerating fails all three; a steady flow with large slow fluctuations
// (regime A's swinging core) passes the first; a bed that has come to rest, its energy
// still decaying by orders of magnitude, passes the third.
#include <cstddef>
#include <span>

namespace chuteflow::analysis {

struct SteadyState {
    bool steady = false;
    double relative_change = 0; // (second half - first half) / mean
    double change_sigma = 0;    // the change in combined standard errors
};

inline constexpr double kSteadyRelativeTolerance = 0.02;
inline constexpr double kSteadySigmas = 3.0;
// The total kinetic energy (mgD) below which the grains are at rest: it bounds every grain's
// speed by sqrt(2 kAtRest / m), 4.5e-5 sqrt(gD) for a grain of diameter D, so that none moves
// more than 0.02 D over the paper's 500 sqrt(D/g) averaging window.
inline constexpr double kAtRest = 1e-9;
// How long the energy must stay below kAtRest, sample after sample, for run.stop_when_steady
// to take a bed for one at rest without waiting for a field window of it (a bed at rest
// stays at rest: its energy is steady, zero): 10^4 contact times, hundreds of the slowest
// elastic periods of the paper's channel, and a tenth of its averaging window.
inline constexpr double kRestWindow = 50.0;

// Needs at least 32 samples; fewer are never steady.
SteadyState kinetic_energy_steady(std::span<const double> kinetic_energy);

// Whether every sample of the last kRestWindow of time is below kAtRest; never before t
// reaches kRestWindow.
bool at_rest_over_last(std::span<const double> t, std::span<const double> kinetic_energy);

// The test of run.stop_when_steady, on a time series (t increasing): whether the kinetic
// energy of the last `window` of time is steady (never before t reaches `window`), or the
// grains at rest over the last kRestWindow. A run that passes it averages one more window
// and stops, so that its averaging window starts once the energy has saturated (tested on
// a synthetic saturation, tests/test_analysis.cpp) or the bed has come to rest.
bool steady_over_last(std::span<const double> t, std::span<const double> kinetic_energy,
                      double window);

// How often a run makes that test: every kSteadyTestEvery samples (rows of the series).
inline constexpr std::size_t kSteadyTestEvery = 10;

// The first time at which a run with run.stop_when_steady would have found its energy
// steady: the first row k (k a multiple of kSteadyTestEvery) whose series up to it passes
// steady_over_last; NaN when none does. Such a run then averages one more window and
// stops, so this time plus the window is where it would have ended (docs/performance.md's
// time to solution, measured on runs made without the stop).
double first_steady_time(std::span<const double> t, std::span<const double> kinetic_energy,
                         double window);

} // namespace chuteflow::analysis

#pragma once
// Whether the kinetic energy is steady over the averaging window.
//
// Criterion: the window's samples are split in two halves; the flow is steady when the
// means of the halves differ by less than three combined standard errors (block averaging)
// or by less than 2 % of their mean, or when both means are below kAtRest (grains at rest).
// A flow still accelerating fails all three; a steady flow with large slow fluctuations
// (regime A's swinging core) passes the first; a bed at rest whose vibration has decayed
// to round-off passes the third (one still vibrating, as beds at rest do, is what
// at_rest_over_last below recognises for run.stop_when_steady).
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
// The total kinetic energy (mgD) below which a window's halves are taken for grains at rest
// (summary.json's `steady`): it bounds every grain's speed by sqrt(2 kAtRest / m).
inline constexpr double kAtRest = 1e-9;

// A bed at rest, for run.stop_when_steady (which then need not wait for a field window of
// it: a bed at rest stays at rest). Its grains still vibrate: with no tangential damping
// (the default) the bed's elastic modes on the contacts' tangential springs barely decay,
// and a bed that came to rest at 10 deg kept 4e-11 to 2e-8 mgD a grain (docs/performance.md). So
// the test is not on round-off but on what a rearrangement needs. Over the last
// kRestWindow of time, every sample's kinetic energy per grain stays below
// kRestEnergyPerGrain (speeds ~1e-3 sqrt(gD): climbing over a neighbour takes ~0.1 mgD),
// and the centre of mass moves less than kRestDisplacement along the flow (the integral of
// vx_mean: no creep, less than 1e-2 D over the paper's 500 window). kRestWindow: 10^4
// contact times, hundreds of the slowest elastic periods of the paper's channel, a tenth of
// its averaging window.
inline constexpr double kRestEnergyPerGrain = 1e-6; // mgD
inline constexpr double kRestDisplacement = 1e-3;   // D
inline constexpr double kRestWindow = 50.0;

// A run's time series as the tests read it (t increasing).
struct EnergySeries {
    std::span<const double> t, kinetic_energy, vx_mean;
    std::size_t grains = 1;
    // Its first `rows` rows.
    EnergySeries first(std::size_t rows) const;
};

// Needs at least 32 samples; fewer are never steady.
SteadyState kinetic_energy_steady(std::span<const double> kinetic_energy);

// Rows of a sampled series' times `t` (ascending): the first of the last `window` of time,
// and the first at or after `time` (a sample's own time, kept as a double: 1e-9 of slack).
std::size_t first_row_of_last(std::span<const double> t, double window);
std::size_t first_row_at(std::span<const double> t, double time);

// Whether the bed was at rest over the last kRestWindow of the series (above); never before
// t reaches kRestWindow.
bool at_rest_over_last(const EnergySeries& s);

// Whether the bed was at rest from row `first_row` to the end: at rest over the last
// kRestWindow, every sample below the rest bound and the centre of mass moving less than
// kRestDisplacement per kRestWindow (1e-2 D over the paper's 500 window). summary.json's
// `steady` holds for a window at rest, whose vibration's halves need not agree (they decay).
bool at_rest_through(const EnergySeries& s, std::size_t first_row);

// The test of run.stop_when_steady: whether the kinetic energy of the last `window` of time
// is steady (never before t reaches `window`), or the bed at rest over the last
// kRestWindow. A run that passes it averages one more window and stops, so that its
// averaging window starts once the energy has saturated (tested on a synthetic saturation,
// tests/test_analysis.cpp) or the bed has come to rest.
bool steady_over_last(const EnergySeries& s, double window);

// How often a run makes that test: every kSteadyTestEvery samples (rows of the series).
inline constexpr std::size_t kSteadyTestEvery = 10;

// The first time at which a run with run.stop_when_steady would have found its energy
// steady: the first row k (k a multiple of kSteadyTestEvery) whose series up to it passes
// steady_over_last; NaN when none does. Such a run then averages one more window and
// stops, so this time plus the window is where it would have ended (docs/performance.md's
// time to solution, measured on runs made without the stop).
double first_steady_time(const EnergySeries& s, double window);

} // namespace chuteflow::analysis

#pragma once
// run.stop_when_known: a point stops when its answers are known (docs/sweeps.md, "Stopping
// when the answers are known"). Two phases, each decided from the run's own data:
//
// 1. Saturation, from the time series alone (test_saturation): the exponential fit of V(t)
//    over the whole series says how much of the transient remains at its end,
//    |V_L - V_0| exp(-(t - t_0) / tau); it must be below half the error bar asked of the
//    window's mean velocity (so that what is left of the transient biases that mean by less
//    than half its error), and the kinetic energy of the last kSaturationTrendWindow must be
//    steady (its halves within 3 standard errors or 2 %, kinetic_energy_steady). Where the
//    fit sees no saturation (no transient at all: a start from a developed state), the mean
//    velocity of that stretch must be steady by the same test. A bed at rest
//    (at_rest_over_last) is its own case: it averages kRestAveraging and stops.
// 2. Averaging, over a window [t_s, t_s + 2h] that starts at saturation and doubles until its
//    answers are known (judge_window): the block-averaging standard errors of vx_mean, mu_b,
//    mu_w, the wall-weight ratio and C_M within the targets below (the blocking errors
//    grow with slow fluctuations: no separate test of the energy's trend is needed once
//    saturated), the halves' mean velocities within the vx_mean target of each other, the
//    window's drift of vx_mean times the fit's tau (what a relaxation at that rate has still
//    to go) within it too, their regime labels the same, and, for an
//    oscillating flow (an oscillation of the kinetic energy, of com_y or of the core's own
//    lateral position that the classifier counts: Oscillation::returns), at least
//    kOscillationPeriods whole periods. Doubling keeps the halves cheap: the first half of
//    the next window is the whole of this one. A window whose halves' mean velocities differ
//    beyond the target and beyond kRelaxingSigmas of their combined errors (with no
//    oscillation asking more) was still relaxing, not short: it moves on by a half instead,
//    its second half the next window's first, so that the mean does not carry the transient
//    (a start near V_L: a fast change of the structure, which the saturation fit reads as
//    the whole transient, then the slower approach of the velocity).
// run.duration stays the cap: a run that reaches it stops there (`cap`).
//
// The targets are what the paper's figures resolve, fixed before any band was run (never
// tuned to make a label come out; docs/sweeps.md gives the reasons).
#include "analysis/blocking.hpp"
#include "analysis/regime.hpp"
#include "analysis/saturation_fit.hpp"
#include "analysis/steady_state.hpp"

#include <limits>
#include <span>
#include <string>

namespace chuteflow::analysis {

// Standard errors asked of the window's means.
inline constexpr double kTargetVxRelative = 0.01;   // of |vx_mean|
inline constexpr double kTargetVxAbsolute = 0.01;   // sqrt(gD), for flows slower than 1
inline constexpr double kTargetFriction = 0.005;    // mu_b and mu_w
inline constexpr double kTargetWallWeight = 0.001;  // wall_weight_ratio
inline constexpr double kTargetComZRelative = 0.01; // of C_M
inline constexpr double kTargetComZAbsolute = 0.02; // D, for beds thinner than 2 D
// Saturation: the remaining transient below this fraction of the vx_mean target.
inline constexpr double kTransientFraction = 0.5;
// The stretch whose kinetic energy must be steady at saturation (and the least time a run
// takes before it can saturate).
inline constexpr double kSaturationTrendWindow = 50.0;
// The first window's half (the shortest window is twice this: 1,000 samples at the default
// sample interval, 16 blocks of 6 sqrt(D/g) for the blocking error).
inline constexpr double kFirstHalfWindow = 50.0;
// A bed at rest averages this long after rest is seen, then stops.
inline constexpr double kRestAveraging = 50.0;
// An oscillating flow averages over at least this many whole periods.
inline constexpr double kOscillationPeriods = 3.0;
// Halves further apart than this many combined standard errors (and than the target) tell
// a trend from the noise of a short window.
inline constexpr double kRelaxingSigmas = 3.0;

// The error bar asked of the mean velocity of a flow of mean velocity v.
double vx_target(double v);

struct SaturationTest {
    bool saturated = false;
    bool at_rest = false;
    bool fit_used = false; // the fit saw the saturation; else the velocity's halves were used
    double remaining = std::numeric_limits<double>::quiet_NaN(); // the transient left
    double tolerance = std::numeric_limits<double>::quiet_NaN(); // what it had to be below
};

// At the series' last row. Never saturated before kSaturationTrendWindow has passed since
// the series' first row.
SaturationTest test_saturation(const EnergySeries& s);

// What a window's judge reads: its means with error bars, the whole window's regime (for
// its oscillations) and the labels of its halves.
struct WindowEvidence {
    double window = 0; // its length
    Estimate vx_mean, mu_b, mu_w, wall_weight_ratio, com_z;
    const Regime* whole = nullptr;
    std::string first_half = "?", second_half = "?";
    // The halves' mean velocities: the window's answer must not depend on the half (a slow
    // creep the single-exponential fit missed shows here).
    double vx_first_half = 0, vx_second_half = 0;
    // Their standard errors (NaN: unknown, which never reads as a trend).
    double vx_first_half_err = std::numeric_limits<double>::quiet_NaN();
    double vx_second_half_err = std::numeric_limits<double>::quiet_NaN();
    // The window's drift of vx_mean (least-squares slope, per sqrt(D/g)) and the saturation
    // fit's tau (NaN where the fit saw none): a flow relaxing with time constant tau and
    // moving at that slope has slope x tau still to go, which must be within the vx_mean
    // target. Where tau exceeds half the window this asks more than the halves do (a creep of
    // 0.002 a unit with tau 131 passes a 100-window's halves, 0.09 apart, but has 0.24 to go).
    double vx_slope = std::numeric_limits<double>::quiet_NaN();
    double tau = std::numeric_limits<double>::quiet_NaN();
    // The bed at rest through the window (at_rest_through): nothing moves, so everything is
    // known (a bed that settled after it saturated as a flow; its vanishing energy's relative
    // fluctuations would otherwise read as an oscillation).
    bool at_rest = false;
};

struct WindowVerdict {
    bool known = false;
    std::string unmet;       // what is not yet known, comma-separated (empty when known)
    double least_window = 0; // the window the oscillations ask for (0: none)
    std::string first_half = "?", second_half = "?"; // the halves' labels judged
    bool at_rest = false;                            // the window was at rest: stop as rest
    bool relaxing = false; // the halves differ beyond their noise: move on, do not double
};

WindowVerdict judge_window(const WindowEvidence& e);

// vx_mean's least-squares slope over the rows of t >= window_start (WindowEvidence::vx_slope).
double window_drift(std::span<const double> t, std::span<const double> vx_mean,
                    double window_start);

enum class StopReason { none, saturated, rest, cap };
const char* stop_reason_name(StopReason r); // "", "saturated", "rest", "cap"

// What the rule knows of a run so far (a checkpoint carries it).
struct StopState {
    bool averaging = false; // saturation (or rest) seen: the window runs
    bool at_rest = false;
    StopReason reason = StopReason::none; // set once the run is to stop
    // The window's start: where saturation was seen, later where a window still relaxing
    // moved it.
    double saturated_at = std::numeric_limits<double>::quiet_NaN();
    double seen_at = std::numeric_limits<double>::quiet_NaN(); // where saturation was seen
    double half = 0; // the window's half: it ends at saturated_at + 2 half
    double remaining = std::numeric_limits<double>::quiet_NaN(); // at saturation
    double tolerance = std::numeric_limits<double>::quiet_NaN();
    std::string unmet; // the last verdict's
    std::string first_half = "?", second_half = "?";
    double least_window = 0;

    bool done() const { return reason != StopReason::none; }
    double midpoint() const { return saturated_at + half; }
    double window_end() const { return saturated_at + 2.0 * half; }
    bool operator==(const StopState&) const = default;
};

// The rule's steps, each changing the state; the run loop asks them (app/known_stop.hpp).
// After a test sample in the transient: true when saturation or rest was seen at the series'
// last time (the window then starts there).
bool look_for_saturation(StopState& state, const EnergySeries& s);
// At state.window_end(): stop (reason saturated, or rest for a bed at rest, seen at rest
// before the window or through it), move the window on by its half (still relaxing), or
// double it.
void judge(StopState& state, const WindowVerdict& v);
// At the cap, not yet known: stop there.
void reach_cap(StopState& state);

// What the rule decided between two of its states, for a run's log (one line, no newline):
// saturation or rest seen and the window planned, a window judged not yet known and why (so
// that a long window can be traced to the tests that asked it), the stop. Empty where
// nothing changed.
std::string describe_change(const StopState& before, const StopState& after);

} // namespace chuteflow::analysis

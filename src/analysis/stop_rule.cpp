#include "analysis/stop_rule.hpp"

#include "analysis/statistics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace chuteflow::analysis {

double vx_target(double v) {
    return std::max(kTargetVxRelative * std::abs(v), kTargetVxAbsolute);
}

namespace {
// An error bar within its target (an unknown error, too few samples, is not).
bool within(const Estimate& e, double target) {
    return std::isfinite(e.error) && e.error <= target;
}

void add(std::string& list, const char* what) {
    if (!list.empty()) list += ", ";
    list += what;
}
} // namespace

SaturationTest test_saturation(const EnergySeries& s) {
    SaturationTest r;
    const auto& t = s.t;
    if (t.empty()) return r;
    if (at_rest_over_last(s)) {
        r.saturated = r.at_rest = true;
        return r;
    }
    if (t.back() - t.front() < kSaturationTrendWindow) return r;
    const std::size_t first = first_row_of_last(t, kSaturationTrendWindow);
    if (!kinetic_energy_steady(s.kinetic_energy.subspan(first)).steady) return r;
    const SaturationFit fit = fit_saturation(t, s.vx_mean);
    const double span = t.back() - t.front();
    r.fit_used = fit.converged && fit.tau > 0 && fit.tau <= span;
    if (r.fit_used) {
        r.remaining = std::abs(fit.v_limit - fit.v_initial) * std::exp(-span / fit.tau);
        r.tolerance = kTransientFraction * vx_target(fit.v_limit);
        r.saturated = r.remaining <= r.tolerance;
    } else {
        // No saturation to fit (none left, or none begun): the velocity itself must be steady.
        r.saturated = kinetic_energy_steady(s.vx_mean.subspan(first)).steady;
    }
    return r;
}

double window_drift(std::span<const double> t, std::span<const double> vx_mean,
                    double window_start) {
    const std::size_t from = first_row_at(t, window_start);
    return least_squares_slope(t.subspan(from), vx_mean.subspan(from));
}

WindowVerdict judge_window(const WindowEvidence& e) {
    WindowVerdict v;
    v.first_half = e.first_half;
    v.second_half = e.second_half;
    if (e.at_rest) {
        v.known = v.at_rest = true;
        return v;
    }
    if (!within(e.vx_mean, vx_target(e.vx_mean.value))) add(v.unmet, "vx_mean");
    if (!within(e.mu_b, kTargetFriction)) add(v.unmet, "mu_b");
    // mu_w is undefined without wall contacts (periodic_y): nothing to know.
    if (std::isfinite(e.mu_w.value) && !within(e.mu_w, kTargetFriction)) add(v.unmet, "mu_w");
    if (!within(e.wall_weight_ratio, kTargetWallWeight)) add(v.unmet, "wall_weight_ratio");
    if (!within(e.com_z,
                std::max(kTargetComZRelative * std::abs(e.com_z.value), kTargetComZAbsolute)))
        add(v.unmet, "com_z");
    if (!(std::abs(e.vx_second_half - e.vx_first_half) <= vx_target(e.vx_mean.value)))
        add(v.unmet, "vx_halves");
    if (std::isfinite(e.vx_slope) && std::isfinite(e.tau) &&
        !(std::abs(e.vx_slope) * e.tau <= vx_target(e.vx_mean.value)))
        add(v.unmet, "vx_drift");
    if (e.first_half != e.second_half) add(v.unmet, "regime_halves");
    if (e.whole) {
        const RegimeFeatures& f = e.whole->features;
        // The oscillations the classifier counts: the kinetic energy's, and a lateral swing
        // (com_y's, or the core's own) whose return stands two Bartlett standard errors
        // above zero. A return within them is the slow wander of a window's last lags,
        // whose "period" grows with the window (~0.4 of it): asked three of them, the
        // window would double to the cap.
        double period = 0;
        if (f.energy_oscillates) period = std::max(period, f.energy.period);
        for (const Oscillation* o : {&f.lateral, &f.core_swing})
            if (o->returns(kOscillationCoherence)) period = std::max(period, o->period);
        v.least_window = kOscillationPeriods * period;
        if (e.window < v.least_window) add(v.unmet, "oscillation_periods");
    }
    v.known = v.unmet.empty();
    const double apart = std::abs(e.vx_second_half - e.vx_first_half);
    v.relaxing = !v.known && apart > vx_target(e.vx_mean.value) &&
                 apart > kRelaxingSigmas * std::hypot(e.vx_first_half_err, e.vx_second_half_err) &&
                 e.window >= v.least_window;
    return v;
}

const char* stop_reason_name(StopReason r) {
    switch (r) {
    case StopReason::saturated:
        return "saturated";
    case StopReason::rest:
        return "rest";
    case StopReason::cap:
        return "cap";
    default:
        return "";
    }
}

bool look_for_saturation(StopState& state, const EnergySeries& s) {
    if (state.averaging || state.done() || s.t.empty()) return false;
    const SaturationTest r = test_saturation(s);
    if (!r.saturated) return false;
    state.averaging = true;
    state.at_rest = r.at_rest;
    state.saturated_at = state.seen_at = s.t.back();
    state.half = r.at_rest ? 0.5 * kRestAveraging : kFirstHalfWindow;
    state.remaining = r.remaining;
    state.tolerance = r.tolerance;
    return true;
}

void judge(StopState& state, const WindowVerdict& v) {
    state.unmet = v.unmet;
    state.least_window = v.least_window;
    state.first_half = v.first_half;
    state.second_half = v.second_half;
    if (state.at_rest || v.at_rest) {
        state.at_rest = true;
        state.reason = StopReason::rest;
    } else if (v.known) {
        state.reason = StopReason::saturated;
    } else if (v.relaxing) {
        state.saturated_at += state.half;
    } else {
        state.half *= 2.0;
    }
}

void reach_cap(StopState& state) {
    if (!state.done()) state.reason = StopReason::cap;
}

std::string describe_change(const StopState& before, const StopState& after) {
    if (after.averaging && !before.averaging) {
        if (after.at_rest)
            return fmt::format("at rest at t = {:g}: averaging to {:g}", after.saturated_at,
                               after.window_end());
        return fmt::format("saturated at t = {:g} (transient left {:.3g}, below {:.3g}): "
                           "window [{:g}, {:g}]",
                           after.saturated_at, after.remaining, after.tolerance, after.saturated_at,
                           after.window_end());
    }
    if (after.done() && !before.done()) {
        if (after.reason == StopReason::cap)
            return fmt::format("the cap reached, not yet known ({}): stop",
                               after.unmet.empty() ? "not saturated" : after.unmet);
        return fmt::format("window [{:g}, {:g}] known: stop ({})", after.saturated_at,
                           after.window_end(), stop_reason_name(after.reason));
    }
    if (after.averaging && after.saturated_at > before.saturated_at) {
        return fmt::format("window [{:g}, {:g}] still relaxing ({}; halves {}, {}): moved on to "
                           "[{:g}, {:g}]",
                           before.saturated_at, before.window_end(), after.unmet, after.first_half,
                           after.second_half, after.saturated_at, after.window_end());
    }
    if (after.averaging && after.half > before.half) {
        std::string why = after.unmet;
        if (after.least_window > 0)
            why += fmt::format("; the oscillations ask a window of {:.4g}", after.least_window);
        return fmt::format("window [{:g}, {:g}] not known ({}; halves {}, {}): doubled to "
                           "[{:g}, {:g}]",
                           after.saturated_at, after.midpoint(), why, after.first_half,
                           after.second_half, after.saturated_at, after.window_end());
    }
    return {};
}

} // namespace chuteflow::analysis

#include "analysis/scaling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace chuteflow::analysis {

namespace {
double radians(double deg) {
    return deg * std::numbers::pi / 180.0;
}
} // namespace

std::string velocity_exclusion(const ScalingPoint& p, const ScalingRange& range) {
    if (p.angle_deg < range.min_angle_deg || p.angle_deg > range.max_angle_deg)
        return fmt::format("angle outside [{}, {}] deg", range.min_angle_deg, range.max_angle_deg);
    if (!(p.mass_holdup > 0)) return "no grains";
    if (!p.fit_converged || !std::isfinite(p.v_limit)) return "V(t) fit did not converge";
    if (!(p.v_limit > 0)) return "does not flow (V_L <= 0)";
    if (!(p.tau > 0)) return "no saturation (tau <= 0)";
    if (p.run_time < kSaturatedTaus * p.tau)
        return fmt::format("not saturated (run {:.4g} < {} tau = {:.4g})", p.run_time,
                           kSaturatedTaus, kSaturatedTaus * p.tau);
    return {};
}

double paper_law_speed_ratio(double from_deg, double to_deg) {
    const double from = kPaperLawA * std::sin(radians(from_deg)) + kPaperLawB;
    const double to = kPaperLawA * std::sin(radians(to_deg)) + kPaperLawB;
    return from > 0.0 && to > 0.0 ? to / from : 1.0;
}

ScalingAnalysis analyze_scaling(const std::vector<ScalingPoint>& points, double width,
                                double wall_friction, const ScalingRange& range) {
    ScalingAnalysis out;
    out.range = range;
    out.expected_com_slope = width / (2.0 * wall_friction);
    std::vector<ScalingPoint> v, c;
    for (const auto& p : points) {
        out.velocity_exclusion.push_back(velocity_exclusion(p, range));
        if (!out.velocity_exclusion.back().empty()) continue;
        v.push_back(p);
        if (p.supported) c.push_back(p);
    }
    out.velocity_points = v.size();
    out.supported_points = c.size();
    for (const auto& p : v)
        if (p.mass_holdup != v.front().mass_holdup) out.alpha_determined = true;

    // alpha = 1/4: linear in (A, B), solved by the same least squares (one step).
    out.velocity_quarter = fit_least_squares(v.size(), {100.0, 0.0}, [&](auto p, auto r, auto j) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            const double h = std::pow(v[i].mass_holdup, 0.25),
                         s = std::sin(radians(v[i].angle_deg));
            r[i] = h * (p[0] * s + p[1]) - v[i].v_limit;
            j[2 * i] = h * s;
            j[2 * i + 1] = h;
        }
    });
    if (out.alpha_determined && v.size() > 3) {
        const auto& q = out.velocity_quarter.params;
        out.velocity = fit_least_squares(v.size(), {0.25, q[0], q[1]}, [&](auto p, auto r, auto j) {
            for (std::size_t i = 0; i < v.size(); ++i) {
                const double lh = std::log(v[i].mass_holdup), h = std::exp(p[0] * lh);
                const double s = std::sin(radians(v[i].angle_deg)), shape = p[1] * s + p[2];
                r[i] = h * shape - v[i].v_limit;
                j[3 * i] = lh * h * shape;
                j[3 * i + 1] = h * s;
                j[3 * i + 2] = h;
            }
        });
    }

    // C_M = a tan(theta) + b_h: parameter 0 is a, parameter 1 + k the k-th holdup's b.
    std::vector<double> holdups;
    for (const auto& p : c) holdups.push_back(p.mass_holdup);
    std::sort(holdups.begin(), holdups.end());
    holdups.erase(std::unique(holdups.begin(), holdups.end()), holdups.end());
    std::vector<std::size_t> group(c.size());
    for (std::size_t i = 0; i < c.size(); ++i)
        group[i] = static_cast<std::size_t>(
            std::lower_bound(holdups.begin(), holdups.end(), c[i].mass_holdup) - holdups.begin());
    const std::size_t np = 1 + holdups.size();
    std::vector<double> start(np, 0.0);
    start[0] = out.expected_com_slope;
    // The slope needs two angles at one holdup at least; otherwise it is left unfitted.
    bool slope_determined = false;
    for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t k = i + 1; k < c.size(); ++k)
            if (group[i] == group[k] && c[i].angle_deg != c[k].angle_deg) slope_determined = true;
    if (slope_determined) {
        out.com_line = fit_least_squares(c.size(), start, [&](auto p, auto r, auto j) {
            for (std::size_t i = 0; i < c.size(); ++i) {
                const double t = std::tan(radians(c[i].angle_deg));
                r[i] = p[0] * t + p[1 + group[i]] - c[i].com_z;
                for (std::size_t q = 0; q < np; ++q) j[np * i + q] = 0.0;
                j[np * i] = t;
                j[np * i + 1 + group[i]] = 1.0;
            }
        });
    }
    for (std::size_t k = 0; k < holdups.size(); ++k) {
        HoldupIntercept h;
        h.mass_holdup = holdups[k];
        h.points = static_cast<std::size_t>(std::count(group.begin(), group.end(), k));
        h.b = out.com_line.converged ? out.com_line.params[1 + k] : NAN;
        h.b_err = out.com_line.converged ? out.com_line.errors[1 + k] : NAN;
        out.intercepts.push_back(h);
    }
    return out;
}

} // namespace chuteflow::analysis

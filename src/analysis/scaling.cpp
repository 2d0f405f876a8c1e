#include "analysis/scaling.hpp"

#include <cmath>
#include <numbers>

namespace chuteflow::analysis {

namespace {
double radians(double deg) {
    return deg * std::numbers::pi / 180.0;
}
} // namespace

bool saturated(const ScalingPoint& p) {
    return p.fit_converged && std::isfinite(p.v_limit) && p.tau > 0 &&
           p.run_time >= kSaturatedTaus * p.tau && p.mass_holdup > 0;
}

ScalingAnalysis analyse_scaling(const std::vector<ScalingPoint>& points, double width,
                                double wall_friction) {
    ScalingAnalysis out;
    out.expected_com_slope = width / (2.0 * wall_friction);
    std::vector<ScalingPoint> v, c;
    for (const auto& p : points)
        if (saturated(p)) {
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
    out.com_line =
        fit_least_squares(c.size(), {out.expected_com_slope, 0.0}, [&](auto p, auto r, auto j) {
            for (std::size_t i = 0; i < c.size(); ++i) {
                const double t = std::tan(radians(c[i].angle_deg));
                r[i] = p[0] * t + p[1] - c[i].com_z;
                j[2 * i] = t;
                j[2 * i + 1] = 1.0;
            }
        });
    return out;
}

} // namespace chuteflow::analysis

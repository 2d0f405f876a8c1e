#pragma once
// The scaling analysis of a sweep (the paper's section 4 and appendix):
// - V_L = H^alpha (A sin(theta) + B), alpha free, and with alpha = 1/4 fixed (Fig. 7b:
//   A ~ 122, B ~ -37 at W = 68);
// - C_M = a tan(theta) + b over the supported flows (regimes C and A), a compared with
//   W / (2 mu_m) (Fig. 4b and the appendix's force balance).
// Which points enter: a V_L fit that converged with the run at least kSaturatedTaus
// saturation times long (the limit velocity is then within e^-3 = 5 % of the
// extrapolation, not a guess of it). Errors are the fits' standard errors scaled by the
// residual scatter.
#include "analysis/least_squares.hpp"

#include <cstddef>
#include <vector>

namespace chuteflow::analysis {

inline constexpr double kSaturatedTaus = 3.0;

struct ScalingPoint {
    double angle_deg = 0, mass_holdup = 0;
    double v_limit = 0, tau = 0, run_time = 0;
    bool fit_converged = false;
    double com_z = 0;
    bool supported = false; // regime C or A
};

struct ScalingAnalysis {
    LeastSquaresFit velocity;         // alpha, A, B (needs two holdups or more)
    LeastSquaresFit velocity_quarter; // A, B with alpha = 1/4
    LeastSquaresFit com_line;         // a, b
    double expected_com_slope = 0;    // W / (2 mu_m)
    std::size_t velocity_points = 0, supported_points = 0;
    bool alpha_determined = false; // more than one holdup among the points
};

bool saturated(const ScalingPoint& p);

ScalingAnalysis analyse_scaling(const std::vector<ScalingPoint>& points, double width,
                                double wall_friction);

} // namespace chuteflow::analysis

#pragma once
// The scaling analysis of a sweep (the paper's section 4 and appendix):
// - V_L = H^alpha (A sin(theta) + B), alpha free, and with alpha = 1/4 fixed (Fig. 7b:
//   A ~ 122, B ~ -37 at W = 68);
// - C_M = a tan(theta) + b(H) over the supported flows (regimes C and A): one slope common
//   to all holdups, one intercept per holdup (Fig. 4b: a = 54.6 D for every holdup, b
//   rising with H), a compared with W / (2 mu_m).
// Which points enter the velocity law: those that flow and saturate -- a V(t) fit that
// converged with V_L > 0 and tau > 0, the run at least kSaturatedTaus saturation times long
// (the limit velocity then within e^-3 = 5 % of the extrapolation, not a guess of it) --
// within the declared angle range (the law is negative below ~18 deg: slow dense points
// there would bias A and B). Every point gets the reason it was left out. Errors are the
// fits' standard errors scaled by the residual scatter.
#include "analysis/least_squares.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace chuteflow::analysis {

inline constexpr double kSaturatedTaus = 3.0;
// The default angle range of the velocity law, deg (a sweep may declare its own).
inline constexpr double kScalingMinAngle = 20.0, kScalingMaxAngle = 90.0;

// The paper's law at alpha = 1/4 and W = 68 (Fig. 7b), in sqrt(gD) at H = 1.
inline constexpr double kPaperLawA = 122.0, kPaperLawB = -37.0;

// V_L(to) / V_L(from) by the paper's law at one holdup (H^1/4 cancels): 1 where the law is
// not positive at either angle (below ~17.7 deg), where it predicts no flow to scale.
double paper_law_speed_ratio(double from_deg, double to_deg);

struct ScalingPoint {
    double angle_deg = 0, mass_holdup = 0;
    double v_limit = 0, tau = 0, run_time = 0;
    bool fit_converged = false;
    double com_z = 0;
    bool supported = false; // regime C or A
};

struct ScalingRange {
    double min_angle_deg = kScalingMinAngle, max_angle_deg = kScalingMaxAngle;
};

struct HoldupIntercept {
    double mass_holdup = 0, b = 0, b_err = 0;
    std::size_t points = 0;
};

struct ScalingAnalysis {
    LeastSquaresFit velocity;         // alpha, A, B (needs two holdups or more)
    LeastSquaresFit velocity_quarter; // A, B with alpha = 1/4
    LeastSquaresFit com_line;         // a, then one b per holdup (as in `intercepts`)
    std::vector<HoldupIntercept> intercepts;
    double expected_com_slope = 0; // W / (2 mu_m)
    std::size_t velocity_points = 0, supported_points = 0;
    bool alpha_determined = false; // more than one holdup among the points
    ScalingRange range;
    // Per input point, in order: empty when it entered the velocity law, else why not.
    std::vector<std::string> velocity_exclusion;
};

// Why a point does not enter the velocity law (empty when it does).
std::string velocity_exclusion(const ScalingPoint& p, const ScalingRange& range);

ScalingAnalysis analyze_scaling(const std::vector<ScalingPoint>& points, double width,
                                double wall_friction, const ScalingRange& range = {});

} // namespace chuteflow::analysis

#pragma once
// Fit of the exponential saturation V(t) = V_L - (V_L - V_0) exp(-t / tau) of the mean
// streamwise velocity (the paper's Fig. 7a), by GSL's Levenberg-Marquardt.
#include <span>

namespace chuteflow::analysis {

struct SaturationFit {
    double v_limit = 0, v_limit_err = 0;
    double v_initial = 0, v_initial_err = 0;
    double tau = 0, tau_err = 0;
    bool converged = false;
    double residual_rms = 0;
};

// Standard errors: the covariance of the fit scaled by the residual variance (the noise
// level of the data is not known a priori). Needs at least 4 points.
SaturationFit fit_saturation(std::span<const double> t, std::span<const double> v);

} // namespace chuteflow::analysis

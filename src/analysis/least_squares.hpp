#pragma once
// Non-linear least squares (GSL's trust-region Levenberg-Marquardt), shared by every fit of
// the analysis: the saturation of V(t), the scaling law of V_L, the line of C_M(tan theta).
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace chuteflow::analysis {

// Fills the n residuals (model - data) and the n x p Jacobian (row-major, d residual_i /
// d param_k) at the parameters `p`.
using ResidualModel = std::function<void(std::span<const double> p, std::span<double> residuals,
                                         std::span<double> jacobian)>;

struct LeastSquaresFit {
    std::vector<double> params, errors;
    bool converged = false;
    double residual_rms = 0;
    std::size_t points = 0;
};

// Standard errors: the covariance of the fit scaled by the residual variance (the noise of
// the data is not known a priori); zero when there are no more points than parameters.
LeastSquaresFit fit_least_squares(std::size_t points, std::vector<double> start,
                                  const ResidualModel& model);

} // namespace chuteflow::analysis

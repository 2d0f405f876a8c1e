#include "analysis/saturation_fit.hpp"

#include "analysis/least_squares.hpp"

#include <algorithm>
#include <cmath>

namespace chuteflow::analysis {

SaturationFit fit_saturation(std::span<const double> t, std::span<const double> v) {
    SaturationFit out;
    const std::size_t n = t.size();
    if (n < 4 || v.size() != n) return out;
    // Parameters (V_L, V_0, tau). Start: V_0 the first value, V_L the last, tau a third of
    // the duration.
    const double span = std::max(t.back() - t.front(), 1e-12);
    const auto model = [&](std::span<const double> p, std::span<double> r, std::span<double> j) {
        const double vl = p[0], v0 = p[1], tau = p[2];
        for (std::size_t i = 0; i < n; ++i) {
            const double e = std::exp(-t[i] / tau);
            r[i] = vl - (vl - v0) * e - v[i];
            j[3 * i] = 1.0 - e;
            j[3 * i + 1] = e;
            j[3 * i + 2] = -(vl - v0) * e * t[i] / (tau * tau);
        }
    };
    const LeastSquaresFit fit = fit_least_squares(n, {v.back(), v.front(), span / 3.0}, model);
    out.v_limit = fit.params[0];
    out.v_initial = fit.params[1];
    out.tau = fit.params[2];
    out.v_limit_err = fit.errors[0];
    out.v_initial_err = fit.errors[1];
    out.tau_err = fit.errors[2];
    out.residual_rms = fit.residual_rms;
    out.converged = fit.converged && std::isfinite(out.tau) && out.tau > 0.0;
    return out;
}

} // namespace chuteflow::analysis

#include "analysis/oscillation.hpp"

#include <cmath>
#include <vector>

namespace chuteflow::analysis {

Oscillation measure_oscillation(std::span<const double> x, double interval) {
    Oscillation o;
    const std::size_t n = x.size();
    if (n < 8) return o;
    // About the least-squares line through the samples: a drift (a transient still in the
    // window) is no oscillation.
    const double nd = static_cast<double>(n), t_mean = 0.5 * (nd - 1.0);
    double mean = 0.0, cov = 0.0, t_var = 0.0;
    for (double v : x) mean += v;
    mean /= nd;
    for (std::size_t i = 0; i < n; ++i) {
        const double dt = static_cast<double>(i) - t_mean;
        cov += dt * (x[i] - mean);
        t_var += dt * dt;
    }
    const double slope = cov / t_var;
    std::vector<double> r(n);
    double var = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        r[i] = x[i] - mean - slope * (static_cast<double>(i) - t_mean);
        var += r[i] * r[i];
    }
    var /= nd;
    o.mean = mean;
    o.amplitude = std::sqrt(var);
    o.relative = mean != 0.0 ? o.amplitude / std::abs(mean) : 0.0;
    if (var <= 0.0) return o;
    // Autocorrelation up to half the window (longer lags rest on too few pairs).
    const std::size_t max_lag = n / 2;
    std::vector<double> ac(max_lag + 1, 0.0);
    for (std::size_t lag = 0; lag <= max_lag; ++lag) {
        double s = 0.0;
        for (std::size_t i = 0; i + lag < n; ++i) s += r[i] * r[i + lag];
        ac[lag] = s / (static_cast<double>(n - lag) * var);
    }
    std::size_t lag = 1;
    while (lag <= max_lag && ac[lag] >= 0.0) ++lag;
    if (lag > max_lag) return o; // never decorrelates within the window
    std::size_t best = lag;
    for (std::size_t k = lag; k <= max_lag; ++k)
        if (ac[k] > ac[best]) best = k;
    if (ac[best] <= 0.0) return o; // no return of the correlation: noise
    o.period = static_cast<double>(best) * interval;
    o.coherence = ac[best];
    double sum = 0.0;
    for (std::size_t j = 1; j < best; ++j) sum += ac[j] * ac[j];
    o.coherence_error = std::sqrt((1.0 + 2.0 * sum) / nd);
    return o;
}

} // namespace chuteflow::analysis

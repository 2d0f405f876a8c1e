#include "analysis/oscillation.hpp"

#include <cmath>
#include <vector>

namespace chuteflow::analysis {

Oscillation measure_oscillation(std::span<const double> x, double interval) {
    Oscillation o;
    const std::size_t n = x.size();
    if (n < 8) return o;
    double mean = 0.0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(n);
    double var = 0.0;
    for (double v : x) var += (v - mean) * (v - mean);
    var /= static_cast<double>(n);
    o.mean = mean;
    o.amplitude = std::sqrt(var);
    o.relative = mean != 0.0 ? o.amplitude / std::abs(mean) : 0.0;
    if (var <= 0.0) return o;
    // Autocorrelation up to half the window (longer lags rest on too few pairs).
    const std::size_t max_lag = n / 2;
    std::vector<double> r(max_lag + 1, 0.0);
    for (std::size_t lag = 0; lag <= max_lag; ++lag) {
        double s = 0.0;
        for (std::size_t i = 0; i + lag < n; ++i) s += (x[i] - mean) * (x[i + lag] - mean);
        r[lag] = s / (static_cast<double>(n - lag) * var);
    }
    std::size_t lag = 1;
    while (lag <= max_lag && r[lag] >= 0.0) ++lag;
    if (lag > max_lag) return o; // never decorrelates within the window: a drift
    std::size_t best = lag;
    for (std::size_t k = lag; k <= max_lag; ++k)
        if (r[k] > r[best]) best = k;
    if (r[best] <= 0.0) return o; // no return of the correlation: noise
    o.period = static_cast<double>(best) * interval;
    o.coherence = r[best];
    return o;
}

} // namespace chuteflow::analysis

#include "analysis/statistics.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

namespace chuteflow::analysis {

double weighted_median(std::span<const double> values, std::span<const double> weights) {
    const std::size_t n = values.size();
    if (n == 0) return 0.0;
    std::vector<std::size_t> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
        return values[a] < values[b] || (values[a] == values[b] && a < b);
    });
    const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
    double below = 0.0;
    for (std::size_t k : idx) {
        below += weights[k];
        if (below >= 0.5 * total) return values[k];
    }
    return values[idx.back()];
}

double least_squares_slope(std::span<const double> t, std::span<const double> x) {
    const std::size_t n = t.size();
    if (n < 2) return std::numeric_limits<double>::quiet_NaN();
    const double nd = static_cast<double>(n);
    const double t_mean = std::accumulate(t.begin(), t.end(), 0.0) / nd;
    const double x_mean = std::accumulate(x.begin(), x.end(), 0.0) / nd;
    double cov = 0.0, var = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        cov += (t[i] - t_mean) * (x[i] - x_mean);
        var += (t[i] - t_mean) * (t[i] - t_mean);
    }
    return var > 0.0 ? cov / var : std::numeric_limits<double>::quiet_NaN();
}

} // namespace chuteflow::analysis

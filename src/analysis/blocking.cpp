#include "analysis/blocking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace chuteflow::analysis {

double block_standard_error(std::span<const double> series) {
    std::vector<double> x(series.begin(), series.end());
    if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
    double best = 0.0;
    bool any = false;
    while (x.size() >= kMinBlocks || !any) {
        const double n = static_cast<double>(x.size());
        const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
        double var = 0.0;
        for (double v : x) var += (v - mean) * (v - mean);
        best = std::max(best, std::sqrt(var / (n * (n - 1.0))));
        any = true;
        if (x.size() < 2 * kMinBlocks) break;
        std::vector<double> half(x.size() / 2);
        for (std::size_t k = 0; k < half.size(); ++k) half[k] = 0.5 * (x[2 * k] + x[2 * k + 1]);
        x.swap(half);
    }
    return best;
}

Estimate mean_with_error(std::span<const double> s) {
    if (s.empty())
        return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    return {std::accumulate(s.begin(), s.end(), 0.0) / static_cast<double>(s.size()),
            block_standard_error(s)};
}

Estimate function_of_means(const std::vector<std::span<const double>>& series,
                           const std::function<double(const std::vector<double>&)>& g) {
    const std::size_t k = series.size();
    if (k == 0 || series[0].empty())
        return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    const std::size_t n = series[0].size();
    std::vector<double> m(k);
    for (std::size_t a = 0; a < k; ++a) m[a] = mean_with_error(series[a]).value;
    const double value = g(m);
    // Numerical gradient, step scaled to each mean.
    std::vector<double> grad(k);
    for (std::size_t a = 0; a < k; ++a) {
        const double h = 1e-6 * std::max(1.0, std::abs(m[a]));
        std::vector<double> up = m, down = m;
        up[a] += h;
        down[a] -= h;
        grad[a] = (g(up) - g(down)) / (2.0 * h);
    }
    std::vector<double> u(n, 0.0);
    for (std::size_t t = 0; t < n; ++t)
        for (std::size_t a = 0; a < k; ++a) u[t] += grad[a] * (series[a][t] - m[a]);
    return {value, block_standard_error(u)};
}

} // namespace chuteflow::analysis

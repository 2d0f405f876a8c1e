#include "analysis/statistics.hpp"

#include <algorithm>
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

} // namespace chuteflow::analysis

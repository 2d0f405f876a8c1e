#pragma once
// Error bars of time averages of correlated series: block averaging (Flyvbjerg & Petersen,
// J. Chem. Phys. 91, 461, 1989), and its delta-method extension to functions of means.
#include <functional>
#include <span>
#include <vector>

namespace chuteflow::analysis {

struct Estimate {
    double value = 0;
    double error = 0; // standard error; NaN when the series is too short to tell
};

// Standard error of the mean of a correlated series: the series is halved repeatedly by
// averaging neighbours; the error estimate of each level rises while blocks are shorter
// than the correlation time and plateaus beyond. The largest estimate over the levels
// that keep at least kMinBlocks blocks is returned (conservative).
inline constexpr std::size_t kMinBlocks = 16;
double block_standard_error(std::span<const double> series);

Estimate mean_with_error(std::span<const double> series);

// g evaluated at the means of several series, with the error of g from the block
// standard error of the linearised series u_t = sum_k dg/dm_k (x_k,t - m_k).
Estimate function_of_means(const std::vector<std::span<const double>>& series,
                           const std::function<double(const std::vector<double>&)>& g);

} // namespace chuteflow::analysis

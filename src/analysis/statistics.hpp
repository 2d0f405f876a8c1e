#pragma once
// Small statistics used by the measurements.
#include <span>

namespace chuteflow::analysis {

// Weighted median: the smallest value v such that the weight of values <= v reaches half
// of the total. `values` and `weights` have the same length; empty input gives 0.
double weighted_median(std::span<const double> values, std::span<const double> weights);

// The least-squares slope of x against t (same length); NaN for fewer than two distinct t.
double least_squares_slope(std::span<const double> t, std::span<const double> x);

} // namespace chuteflow::analysis

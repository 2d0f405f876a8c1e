#include "analysis/steady_state.hpp"

#include "analysis/blocking.hpp"

#include <algorithm>
#include <cmath>

namespace chuteflow::analysis {

SteadyState kinetic_energy_steady(std::span<const double> ke) {
    SteadyState s;
    if (ke.size() < 2 * kMinBlocks) return s;
    const std::size_t half = ke.size() / 2;
    const Estimate a = mean_with_error(ke.subspan(0, half));
    const Estimate b = mean_with_error(ke.subspan(ke.size() - half, half));
    const double mean = 0.5 * (a.value + b.value), change = b.value - a.value;
    const double sigma = std::sqrt(a.error * a.error + b.error * b.error);
    s.relative_change = mean != 0.0 ? change / mean : 0.0;
    s.change_sigma = sigma > 0.0 ? std::abs(change) / sigma : (change == 0.0 ? 0.0 : INFINITY);
    s.steady = s.change_sigma <= kSteadySigmas ||
               std::abs(s.relative_change) <= kSteadyRelativeTolerance ||
               (a.value < kAtRest && b.value < kAtRest);
    return s;
}

namespace {
// The samples of the last `window` of time.
std::span<const double> last(std::span<const double> t, std::span<const double> ke, double window) {
    const auto first = std::lower_bound(t.begin(), t.end(), t.back() - window) - t.begin();
    return ke.subspan(static_cast<std::size_t>(first));
}
} // namespace

bool at_rest_over_last(std::span<const double> t, std::span<const double> ke) {
    if (t.empty() || t.back() < kRestWindow) return false;
    const auto window = last(t, ke, kRestWindow);
    return std::all_of(window.begin(), window.end(), [](double e) { return e < kAtRest; });
}

bool steady_over_last(std::span<const double> t, std::span<const double> ke, double window) {
    if (t.empty()) return false;
    if (t.back() >= window && kinetic_energy_steady(last(t, ke, window)).steady) return true;
    return at_rest_over_last(t, ke);
}

double first_steady_time(std::span<const double> t, std::span<const double> ke, double window) {
    const std::size_t n = std::min(t.size(), ke.size());
    for (std::size_t k = 0; k < n; k += kSteadyTestEvery)
        if (steady_over_last(t.first(k + 1), ke.first(k + 1), window)) return t[k];
    return NAN;
}

} // namespace chuteflow::analysis

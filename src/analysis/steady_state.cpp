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

EnergySeries EnergySeries::first(std::size_t rows) const {
    return {t.first(rows), kinetic_energy.first(rows), vx_mean.first(rows), grains};
}

std::size_t first_row_of_last(std::span<const double> t, double window) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t.back() - window) -
                                    t.begin());
}

std::size_t first_row_at(std::span<const double> t, double time) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), time - 1e-9) - t.begin());
}

namespace {
// Every sample from row `first` on below the rest bound, and the centre of mass moving less
// than kRestDisplacement per kRestWindow of the stretch (kRestDisplacement over a stretch no
// longer than kRestWindow).
bool at_rest_from(const EnergySeries& s, std::size_t first) {
    const auto& t = s.t;
    const double most = kRestEnergyPerGrain * static_cast<double>(s.grains);
    double displacement = 0; // trapezoids of vx_mean between the stretch's samples
    for (std::size_t k = first; k < t.size(); ++k) {
        if (!(s.kinetic_energy[k] < most)) return false;
        if (k > first) displacement += 0.5 * (s.vx_mean[k] + s.vx_mean[k - 1]) * (t[k] - t[k - 1]);
    }
    const double span = t.back() - t[first];
    return std::abs(displacement) < kRestDisplacement * std::max(1.0, span / kRestWindow);
}
} // namespace

bool at_rest_over_last(const EnergySeries& s) {
    const auto& t = s.t;
    if (t.empty() || t.back() < kRestWindow) return false;
    return at_rest_from(s, first_row_of_last(t, kRestWindow));
}

bool at_rest_through(const EnergySeries& s, std::size_t first_row) {
    return first_row < s.t.size() && at_rest_over_last(s) && at_rest_from(s, first_row);
}

bool steady_over_last(const EnergySeries& s, double window) {
    if (s.t.empty()) return false;
    if (s.t.back() >= window &&
        kinetic_energy_steady(s.kinetic_energy.subspan(first_row_of_last(s.t, window))).steady)
        return true;
    return at_rest_over_last(s);
}

double first_steady_time(const EnergySeries& s, double window) {
    const std::size_t n = std::min({s.t.size(), s.kinetic_energy.size(), s.vx_mean.size()});
    for (std::size_t k = 0; k < n; k += kSteadyTestEvery)
        if (steady_over_last(s.first(k + 1), window)) return s.t[k];
    return NAN;
}

} // namespace chuteflow::analysis

#include "setup/holdup.hpp"

#include <cmath>
#include <numbers>

namespace chuteflow::setup {

double mean_grain_volume(double d, double p) {
    // E[d^3] for d uniform in [a, b] is (b^4 - a^4) / (4 (b - a)).
    const double a = d * (1.0 - p), b = d * (1.0 + p);
    const double mean_cube =
        (p == 0.0) ? d * d * d : (b * b * b * b - a * a * a * a) / (4.0 * (b - a));
    return std::numbers::pi / 6.0 * mean_cube;
}

std::size_t grains_for_holdup(double holdup, double length, double width, double diameter,
                              double polydispersity) {
    const double volume = mean_grain_volume(diameter, polydispersity);
    return static_cast<std::size_t>(std::llround(holdup * length * width / volume));
}

double holdup_of(std::size_t grains, double length, double width, double mean_volume) {
    return static_cast<double>(grains) * mean_volume / (length * width);
}

} // namespace chuteflow::setup

#include "analysis/atmosphere.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace chuteflow::analysis {

ProfileStructure analyze_profile(std::span<const double> z, std::span<const double> nu) {
    ProfileStructure s;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.scale_height = s.scale_height_err = nan;
    if (nu.empty()) {
        s.core_nu_max = s.core_z = s.basal_nu_min = nan;
        return s;
    }
    const std::size_t peak =
        static_cast<std::size_t>(std::max_element(nu.begin(), nu.end()) - nu.begin());
    s.core_nu_max = nu[peak];
    s.core_z = z[peak];
    // The basal layer: from the second bin (the first is cut by the base) up to the core.
    s.basal_nu_min = nu[peak];
    for (std::size_t k = 1; k < peak; ++k) s.basal_nu_min = std::min(s.basal_nu_min, nu[k]);
    s.dense_core =
        s.core_nu_max >= kDenseCore && peak > 1 && s.basal_nu_min < kGasFraction * s.core_nu_max;
    if (!s.dense_core) return s;

    std::vector<double> xs, ys;
    for (std::size_t k = peak + 1; k < nu.size(); ++k)
        if (nu[k] >= kAtmosphereFloor && nu[k] <= 0.5 * s.core_nu_max) {
            xs.push_back(z[k]);
            ys.push_back(std::log(nu[k]));
        }
    s.atmosphere_bins = static_cast<int>(xs.size());
    if (xs.size() < 3) return s;
    const double n = static_cast<double>(xs.size());
    double mx = 0, my = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
        mx += xs[k] / n;
        my += ys[k] / n;
    }
    double sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
        sxx += (xs[k] - mx) * (xs[k] - mx);
        sxy += (xs[k] - mx) * (ys[k] - my);
    }
    const double slope = sxy / sxx, intercept = my - slope * mx;
    double rss = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
        const double e = ys[k] - (intercept + slope * xs[k]);
        rss += e * e;
    }
    const double slope_err = xs.size() > 2 ? std::sqrt(rss / (n - 2.0) / sxx) : nan;
    if (slope < 0.0) {
        s.scale_height = -1.0 / slope;
        s.scale_height_err = slope_err / (slope * slope);
    }
    return s;
}

} // namespace chuteflow::analysis

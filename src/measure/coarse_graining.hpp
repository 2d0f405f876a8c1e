#pragma once
// How a grain's volume is shared among bins: the exact fraction of a sphere lying in each
// slab of a 1D binning. Fields on a (y, z) grid use the product of the y and z fractions:
// mass-conserving (the shares sum to one), with both marginals exact (a grain's share of a
// row of bins, or of a column, is its true sphere/slab overlap).
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace chuteflow::measure {

// Fraction of a sphere of radius r centred at c lying between the planes lo < hi.
inline double sphere_slab_fraction(double c, double r, double lo, double hi) {
    // Volume below height h (relative to the centre), over the sphere's volume.
    auto below = [r](double h) {
        h = std::clamp(h, -r, r);
        const double u = h / r;
        return 0.5 + 0.75 * u - 0.25 * u * u * u;
    };
    return below(hi - c) - below(lo - c);
}

// Calls share(bin, fraction) for each bin of width `bin` (bins [k bin, (k+1) bin), k in
// [0, count)) that the sphere reaches. The part beyond the first or last bin goes to that
// bin (a grain pressed into a wall), or wraps around when `periodic`.
template <typename Share>
void for_each_slab_share(double c, double r, double bin, std::size_t count, bool periodic,
                         Share&& share) {
    const auto n = static_cast<long>(count);
    const long lo = static_cast<long>(std::floor((c - r) / bin));
    const long hi = static_cast<long>(std::floor((c + r) / bin));
    for (long k = lo; k <= hi; ++k) {
        const double f = sphere_slab_fraction(c, r, k * bin, (k + 1) * bin);
        if (f <= 0.0) continue;
        const long target = periodic ? ((k % n) + n) % n : std::clamp(k, 0L, n - 1);
        share(static_cast<std::size_t>(target), f);
    }
}

} // namespace chuteflow::measure

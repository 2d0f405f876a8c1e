#pragma once
// How a grain's volume is shared among bins: the exact fraction of a sphere lying in each
// slab of a 1D binning. Fields on a (y, z) grid use the product of the y and z fractions:
// mass-conserving (the shares sum to one), with both marginals exact (a grain's share of a
// row of bins, or of a column, is its true sphere/slab overlap).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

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

// A contact's share of a bin's stress is the fraction of its branch (a segment in the (y, z)
// plane, from (y0, z0) by (ly, lz)) lying in the bin: so that the contact part of a bin's
// stress is the mean, over the bin, of the force crossing each plane in it. Calls
// piece(y, z, fraction) for each piece of the segment between the grid lines y = k bin_y and
// z = k bin_z (and the extra lines y = cut), with the piece's midpoint; the fractions sum to
// one. `cuts` is scratch space.
template <typename Piece>
void for_each_segment_piece(double y0, double z0, double ly, double lz, double bin_y, double bin_z,
                            const std::vector<double>& extra_y, std::vector<double>& cuts,
                            Piece&& piece) {
    cuts.clear();
    cuts.push_back(0.0);
    cuts.push_back(1.0);
    const auto lines = [&](double start, double length, double bin) {
        if (length == 0.0) return;
        const double a = std::min(start, start + length), b = std::max(start, start + length);
        for (double k = std::ceil(a / bin); k * bin < b; k += 1.0)
            cuts.push_back((k * bin - start) / length);
    };
    lines(y0, ly, bin_y);
    lines(z0, lz, bin_z);
    if (ly != 0.0)
        for (double y : extra_y) {
            const double s = (y - y0) / ly;
            if (s > 0.0 && s < 1.0) cuts.push_back(s);
        }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double f = cuts[k + 1] - cuts[k];
        if (!(f > 0.0)) continue;
        const double s = 0.5 * (cuts[k] + cuts[k + 1]);
        piece(y0 + s * ly, z0 + s * lz, f);
    }
}

} // namespace chuteflow::measure

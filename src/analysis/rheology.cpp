#include "analysis/rheology.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace chuteflow::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The mean velocity's gradient in one bin: d/dy and d/dz of (vx, vy, vz).
struct Gradient {
    std::array<double, 3> dy{}, dz{};
};

// The derivative along a line of bins at bin k (spacing h): central between the neighbours
// that saw grains, one-sided to the one that did, 0 if neither did. `at(k)` is the value,
// `seen(k)` whether the bin saw grains; neighbours past the ends wrap when `periodic`.
template <typename At, typename Seen>
double derivative(std::size_t k, std::size_t n, double h, bool periodic, At&& at, Seen&& seen) {
    if (n < 2) return 0.0;
    const auto neighbour = [&](long d) -> long {
        const long q = static_cast<long>(k) + d;
        if (q >= 0 && q < static_cast<long>(n)) return q;
        if (!periodic || n < 3) return -1;
        return (q + static_cast<long>(n)) % static_cast<long>(n);
    };
    const long lo = neighbour(-1), hi = neighbour(1);
    const bool has_lo = lo >= 0 && seen(static_cast<std::size_t>(lo));
    const bool has_hi = hi >= 0 && seen(static_cast<std::size_t>(hi));
    if (has_lo && has_hi)
        return (at(static_cast<std::size_t>(hi)) - at(static_cast<std::size_t>(lo))) / (2.0 * h);
    if (has_hi) return (at(static_cast<std::size_t>(hi)) - at(k)) / h;
    if (has_lo) return (at(k) - at(static_cast<std::size_t>(lo))) / h;
    return 0.0;
}

// sqrt(2 D':D') for the strain rate of the gradient g (no x derivative).
double shear_rate(const Gradient& g) {
    // D = (grad u + grad u^T) / 2 with rows x, y, z: d/dx = 0.
    const double dxx = 0.0, dyy = g.dy[1], dzz = g.dz[2];
    const double dxy = 0.5 * g.dy[0], dxz = 0.5 * g.dz[0], dyz = 0.5 * (g.dz[1] + g.dy[2]);
    const double trace = (dxx + dyy + dzz) / 3.0;
    const double a = dxx - trace, b = dyy - trace, c = dzz - trace;
    return std::sqrt(2.0 * (a * a + b * b + c * c + 2.0 * (dxy * dxy + dxz * dxz + dyz * dyz)));
}

// The stress invariants and I of every bin, given each bin's gradient.
template <typename GradientOf>
Rheology invariants(const BinAverages& b, GradientOf&& gradient_of) {
    Rheology r;
    const std::size_t n = b.nu.size();
    for (auto* v : {&r.pressure, &r.shear_stress, &r.mu_eff, &r.inertial_number})
        v->assign(b.has_stress() ? n : 0, kNaN);
    r.shear_rate.assign(n, kNaN);
    for (std::size_t k = 0; k < n; ++k) {
        if (b.nu[k] > 0.0) r.shear_rate[k] = shear_rate(gradient_of(k));
        if (!b.has_stress()) continue;
        const auto& s = b.stress;
        const double p = (s[0][k] + s[1][k] + s[2][k]) / 3.0;
        const double a = s[0][k] - p, c = s[1][k] - p, d = s[2][k] - p;
        // The symmetric part's off-diagonal terms (xy, xz, yz with their transposes).
        const double xy = 0.5 * (s[3][k] + s[6][k]), xz = 0.5 * (s[4][k] + s[7][k]),
                     yz = 0.5 * (s[5][k] + s[8][k]);
        const double tau = std::sqrt(0.5 * (a * a + c * c + d * d) + xy * xy + xz * xz + yz * yz);
        r.pressure[k] = p;
        r.shear_stress[k] = tau;
        if (p > 0.0) {
            r.mu_eff[k] = tau / p;
            r.inertial_number[k] = r.shear_rate[k] / std::sqrt(p / kGrainDensity);
        }
    }
    return r;
}

} // namespace

Rheology rheology_of(const FieldMaps& m, bool periodic_y) {
    const BinAverages& b = m.bins;
    const std::array<const std::vector<double>*, 3> v{&b.vx, &b.vy, &b.vz};
    return invariants(b, [&](std::size_t k) {
        const std::size_t iy = k % m.ny, iz = k / m.ny;
        Gradient g;
        for (int c = 0; c < 3; ++c) {
            const auto& u = *v[c];
            g.dy[c] = derivative(
                iy, m.ny, m.bin_y, periodic_y, [&](std::size_t q) { return u[iz * m.ny + q]; },
                [&](std::size_t q) { return b.nu[iz * m.ny + q] > 0.0; });
            g.dz[c] = derivative(
                iz, m.nz, m.bin_z, false, [&](std::size_t q) { return u[q * m.ny + iy]; },
                [&](std::size_t q) { return b.nu[q * m.ny + iy] > 0.0; });
        }
        return g;
    });
}

Rheology rheology_of(const Profile& p) {
    const BinAverages& b = p.bins;
    const std::array<const std::vector<double>*, 3> v{&b.vx, &b.vy, &b.vz};
    const std::size_t n = b.nu.size();
    return invariants(b, [&](std::size_t k) {
        Gradient g;
        for (int c = 0; c < 3; ++c)
            g.dz[c] = derivative(
                k, n, p.bin, false, [&](std::size_t q) { return (*v[c])[q]; },
                [&](std::size_t q) { return b.nu[q] > 0.0; });
        return g;
    });
}

} // namespace chuteflow::analysis

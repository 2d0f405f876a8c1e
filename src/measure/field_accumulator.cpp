#include "measure/field_accumulator.hpp"

#include "measure/coarse_graining.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace chuteflow::measure {

void BinSums::resize(std::size_t bins) {
    for (auto* v : {&volume, &mass, &px, &py, &pz, &mv2}) v->resize(bins, 0.0);
}

void BinSums::add(std::size_t bin, double share, double vol, double m, double vx, double vy,
                  double vz) {
    const double sm = share * m;
    volume[bin] += share * vol;
    mass[bin] += sm;
    px[bin] += sm * vx;
    py[bin] += sm * vy;
    pz[bin] += sm * vz;
    mv2[bin] += sm * (vx * vx + vy * vy + vz * vz);
}

void BinSums::add(const BinSums& o) {
    for (std::size_t b = 0; b < o.size(); ++b) {
        volume[b] += o.volume[b];
        mass[b] += o.mass[b];
        px[b] += o.px[b];
        py[b] += o.py[b];
        pz[b] += o.pz[b];
        mv2[b] += o.mv2[b];
    }
}

FieldAccumulator::FieldAccumulator(const core::Channel& channel, double bin, int threads)
    : channel_(channel), bin_z_(bin), threads_(std::max(1, threads)) {
    ny_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(channel.width / bin)));
    bin_y_ = channel.width / static_cast<double>(ny_);
    thread_grid_.resize(threads_);
    thread_centre_.resize(threads_);
}

void FieldAccumulator::add_sample(const core::Particles& p) {
    const std::size_t n = p.size();
    double top = 0.0;
    for (std::size_t i = 0; i < n; ++i) top = std::max(top, p.z[i] + p.radius[i]);
    const std::size_t nz = static_cast<std::size_t>(top / bin_z_) + 1;
    if (nz * ny_ > grid_.size()) {
        grid_.resize(nz * ny_);
        centre_.resize(nz);
    }
    const double mid = 0.5 * channel_.width;
    const double lo = std::max(0.0, mid - kProfileHalfBand),
                 hi = std::min(channel_.width, mid + kProfileHalfBand);
    const bool periodic_y = channel_.periodic_y;
    // Each thread bins its share of the grains into its own sums; the sums are added in
    // thread order (reproducible for a given thread count).
#pragma omp parallel num_threads(threads_)
    {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        BinSums& g = thread_grid_[t];
        BinSums& c = thread_centre_[t];
        g.resize(0);
        c.resize(0);
        g.resize(nz * ny_);
        c.resize(nz);
        for (std::size_t i = n * t / nt; i < n * (t + 1) / nt; ++i) {
            const double r = p.radius[i], m = p.mass[i];
            const double vol = m * std::numbers::pi / 6.0; // density 6/pi
            const double vx = p.vx[i], vy = p.vy[i], vz = p.vz[i];
            const double in_band = sphere_slab_fraction(p.y[i], r, lo, hi);
            for_each_slab_share(p.z[i], r, bin_z_, nz, false, [&](std::size_t iz, double fz) {
                if (in_band > 0.0) c.add(iz, fz * in_band, vol, m, vx, vy, vz);
                for_each_slab_share(p.y[i], r, bin_y_, ny_, periodic_y,
                                    [&](std::size_t iy, double fy) {
                                        g.add(iz * ny_ + iy, fz * fy, vol, m, vx, vy, vz);
                                    });
            });
        }
    }
    for (int t = 0; t < threads_; ++t) {
        grid_.add(thread_grid_[t]);
        centre_.add(thread_centre_[t]);
    }
    ++samples_;
}

void FieldAccumulator::reset() {
    grid_ = {};
    centre_ = {};
    samples_ = 0;
}

void FieldAccumulator::restore(State s) {
    if (s.grid.size() % ny_ != 0 || s.centre.size() != s.grid.size() / ny_)
        throw std::invalid_argument("field sums do not fit the grid");
    samples_ = s.samples;
    grid_ = std::move(s.grid);
    centre_ = std::move(s.centre);
}

BinAverages FieldAccumulator::average(const BinSums& s,
                                      const std::vector<double>& bin_volume) const {
    BinAverages a;
    const std::size_t bins = s.size();
    for (auto* v : {&a.nu, &a.vx, &a.vy, &a.vz, &a.T}) v->assign(bins, 0.0);
    if (samples_ == 0) return a;
    for (std::size_t b = 0; b < bins; ++b) {
        a.nu[b] = s.volume[b] / (bin_volume[b] * static_cast<double>(samples_));
        if (s.mass[b] <= 0.0) continue;
        const double inv = 1.0 / s.mass[b];
        a.vx[b] = s.px[b] * inv;
        a.vy[b] = s.py[b] * inv;
        a.vz[b] = s.pz[b] * inv;
        const double mean2 = a.vx[b] * a.vx[b] + a.vy[b] * a.vy[b] + a.vz[b] * a.vz[b];
        a.T[b] = std::max(0.0, (s.mv2[b] * inv - mean2) / 3.0);
    }
    return a;
}

FieldMaps FieldAccumulator::maps() const {
    FieldMaps m;
    m.ny = ny_;
    m.nz = grid_.size() / ny_;
    m.bin_y = bin_y_;
    m.bin_z = bin_z_;
    m.bins = average(grid_, std::vector<double>(grid_.size(), channel_.length * bin_y_ * bin_z_));
    return m;
}

Profile FieldAccumulator::profile() const {
    Profile pr;
    pr.bin = bin_z_;
    const double mid = 0.5 * channel_.width;
    pr.band_lo = std::max(0.0, mid - kProfileHalfBand);
    pr.band_hi = std::min(channel_.width, mid + kProfileHalfBand);
    pr.bins =
        average(centre_, std::vector<double>(centre_.size(),
                                             channel_.length * (pr.band_hi - pr.band_lo) * bin_z_));
    return pr;
}

} // namespace chuteflow::measure

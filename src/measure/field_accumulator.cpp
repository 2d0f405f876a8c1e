#include "measure/field_accumulator.hpp"

#include "analysis/regime.hpp"
#include "measure/coarse_graining.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace chuteflow::measure {

namespace {

// A block's bin is fitted with its velocity gradient only when it holds at least this many
// grains' worth of samples (n_eff = (sum w)^2 / sum w^2): a 3-parameter fit of fewer is
// mostly noise.
constexpr double kMinGrainsForGradient = 6.0;
// ... and when the grains' offsets spread over at least this fraction of the bin (standard
// deviation): grains all at one height (a layer against the base) cannot show a gradient.
constexpr double kMinSpreadFraction = 0.05;

// Weighted least squares of v on the selected columns of x = (1, dy, dz), at most 3.
// Returns the residual sums of products of the components (the stress components' order)
// and the degrees of freedom sum w - tr(A^-1 B) (A = X^T W X, B = X^T W^2 X), which make
// the estimate unbiased.
struct Residual {
    std::array<double, kKineticComponents> rss{};
    double dof = 0;
};

Residual fit_bin(const double* m, double min_var_y, double min_var_z) {
    const double s = m[0], s2 = m[1];
    if (s <= 0.0 || s2 <= 0.0) return {};
    const double n_eff = s * s / s2;
    const double my = m[2] / s, mz = m[3] / s;
    const double cyy = m[4] / s - my * my, czz = m[6] / s - mz * mz, cyz = m[5] / s - my * mz;
    std::array<int, 3> col{0, 0, 0};
    int p = 1;
    if (n_eff >= kMinGrainsForGradient) {
        const bool use_y = cyy > min_var_y, use_z = czz > min_var_z;
        if (use_y) col[p++] = 1;
        // Both offsets but nearly collinear (grains along one line): the y term alone.
        if (use_z && !(use_y && cyy * czz - cyz * cyz <= 1e-6 * cyy * czz)) col[p++] = 2;
    }
    // The full matrices in x = (1, dy, dz) from the moments.
    const double A[3][3] = {{m[0], m[2], m[3]}, {m[2], m[4], m[5]}, {m[3], m[5], m[6]}};
    const double B[3][3] = {{m[1], m[7], m[8]}, {m[7], m[9], m[10]}, {m[8], m[10], m[11]}};
    // Inverse of the selected block of A (Gauss-Jordan, p <= 3, symmetric positive).
    double inv[3][3] = {}, a[3][3] = {};
    for (int i = 0; i < p; ++i)
        for (int j = 0; j < p; ++j) {
            a[i][j] = A[col[i]][col[j]];
            inv[i][j] = i == j ? 1.0 : 0.0;
        }
    for (int k = 0; k < p; ++k) {
        const double pivot = a[k][k];
        if (!(pivot > 0.0)) return {};
        for (int j = 0; j < p; ++j) {
            a[k][j] /= pivot;
            inv[k][j] /= pivot;
        }
        for (int i = 0; i < p; ++i) {
            if (i == k) continue;
            const double f = a[i][k];
            for (int j = 0; j < p; ++j) {
                a[i][j] -= f * a[k][j];
                inv[i][j] -= f * inv[k][j];
            }
        }
    }
    Residual r;
    double trace = 0.0;
    for (int i = 0; i < p; ++i)
        for (int j = 0; j < p; ++j) trace += inv[i][j] * B[col[j]][col[i]];
    r.dof = s - trace;
    if (r.dof <= 1e-12 * s) return {};
    // The fit's part of sum w v_a v_b: b_a^T A^-1 b_b (b_a = X^T W v_a).
    const auto explained = [&](int a, int b) {
        const double* va = m + 12 + 4 * a;
        const double* vb = m + 12 + 4 * b;
        double e = 0.0;
        for (int i = 0; i < p; ++i)
            for (int j = 0; j < p; ++j) e += va[col[i]] * inv[i][j] * vb[col[j]];
        return e;
    };
    for (int c = 0; c < 3; ++c) r.rss[c] = std::max(0.0, m[12 + 4 * c + 3] - explained(c, c));
    r.rss[3] = m[24] - explained(0, 1);
    r.rss[4] = m[25] - explained(0, 2);
    r.rss[5] = m[26] - explained(1, 2);
    return r;
}

// Adds a block's residuals to the window's sums (the spread thresholds in units of the
// bins' sizes; the profile band's y offsets are from the channel's centre line).
void fold(const BlockMoments& block, BinSums& sums, double span_y, double span_z) {
    const double vy = kMinSpreadFraction * span_y, vz = kMinSpreadFraction * span_z;
    for (std::size_t b = 0; b < block.size(); ++b) {
        const Residual r = fit_bin(block.m.data() + b * BlockMoments::kPerBin, vy * vy, vz * vz);
        for (std::size_t k = 0; k < kKineticComponents; ++k) sums.kinetic[k][b] += r.rss[k];
        sums.dof[b] += r.dof;
    }
}

} // namespace

namespace {
// Every per-bin array of the sums, in one order (for resizing and adding alike).
template <typename Sums>
auto arrays(Sums& s) {
    std::array<decltype(&s.volume), 6 + kKineticComponents + kStressComponents> a{
        &s.volume, &s.mass, &s.px, &s.py, &s.pz, &s.dof};
    for (std::size_t k = 0; k < kKineticComponents; ++k) a[6 + k] = &s.kinetic[k];
    for (std::size_t k = 0; k < kStressComponents; ++k)
        a[6 + kKineticComponents + k] = &s.contact[k];
    return a;
}
} // namespace

void BinSums::resize(std::size_t bins) {
    for (auto* v : arrays(*this)) v->resize(bins, 0.0);
}

bool BinSums::consistent() const {
    for (const auto* v : arrays(*this))
        if (v->size() != size()) return false;
    return true;
}

void BinSums::add(const BinSums& o) {
    const auto to = arrays(*this);
    const auto from = arrays(o);
    for (std::size_t a = 0; a < to.size(); ++a)
        for (std::size_t b = 0; b < o.size(); ++b) (*to[a])[b] += (*from[a])[b];
}

void BlockMoments::add(std::size_t bin, double w, double dy, double dz, double vx, double vy,
                       double vz) {
    double* q = m.data() + bin * kPerBin;
    const double w2 = w * w;
    q[0] += w;
    q[1] += w2;
    q[2] += w * dy;
    q[3] += w * dz;
    q[4] += w * dy * dy;
    q[5] += w * dy * dz;
    q[6] += w * dz * dz;
    q[7] += w2 * dy;
    q[8] += w2 * dz;
    q[9] += w2 * dy * dy;
    q[10] += w2 * dy * dz;
    q[11] += w2 * dz * dz;
    const double v[3] = {vx, vy, vz};
    for (int c = 0; c < 3; ++c) {
        double* s = q + 12 + 4 * c;
        s[0] += w * v[c];
        s[1] += w * v[c] * dy;
        s[2] += w * v[c] * dz;
        s[3] += w * v[c] * v[c];
    }
    q[24] += w * vx * vy;
    q[25] += w * vx * vz;
    q[26] += w * vy * vz;
}

void BlockMoments::add(const BlockMoments& o) {
    for (std::size_t k = 0; k < o.m.size(); ++k) m[k] += o.m[k];
}

FieldAccumulator::FieldAccumulator(const core::Channel& channel, double bin, int threads,
                                   std::size_t block_samples)
    : channel_(channel), bin_z_(bin), threads_(std::max(1, threads)),
      block_samples_(std::max<std::size_t>(1, block_samples)) {
    ny_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(channel.width / bin)));
    bin_y_ = channel.width / static_cast<double>(ny_);
    thread_grid_.resize(threads_);
    thread_centre_.resize(threads_);
    thread_grid_block_.resize(threads_);
    thread_centre_block_.resize(threads_);
    thread_cuts_.resize(threads_);
    base_bins_ = static_cast<std::size_t>(std::lround(kBaseProfileHeight / kBaseProfileBin));
    base_.assign(base_bins_);
}

double FieldAccumulator::base_band_lo() const {
    return channel_.periodic_y ? 0.0 : std::min(analysis::kWallGasWidth, 0.25 * channel_.width);
}
double FieldAccumulator::base_band_hi() const {
    return channel_.width - base_band_lo();
}

// One pass (few grains lie this low): each grain's exact share of the band and of each bin.
void FieldAccumulator::add_to_base_profile(const core::Particles& p) {
    const std::size_t nb = base_bins_;
    const double lo = base_band_lo(), hi = base_band_hi();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        if (!(p.z[i] - r < kBaseProfileHeight)) continue;
        const double in_band = channel_.periodic_y ? 1.0 : sphere_slab_fraction(p.y[i], r, lo, hi);
        if (in_band <= 0.0) continue;
        const double m = p.mass[i], vol = m * std::numbers::pi / 6.0;
        // Two bins of room above the top: the part of a grain beyond it is dropped, not piled
        // into the top bin.
        for_each_slab_share(p.z[i], r, kBaseProfileBin,
                            nb + 2 * static_cast<std::size_t>(1.0 / kBaseProfileBin), false,
                            [&](std::size_t iz, double fz) {
                                if (iz >= nb) return;
                                const double f = fz * in_band;
                                base_.volume[iz] += f * vol;
                                base_.mass[iz] += f * m;
                                base_.px[iz] += f * m * p.vx[i];
                            });
    }
    ++base_samples_;
}

void FieldAccumulator::add_sample(const core::Particles& p,
                                  const std::vector<core::ContactForce>* contacts) {
    const std::size_t n = p.size();
    double top = 0.0;
    for (std::size_t i = 0; i < n; ++i) top = std::max(top, p.z[i] + p.radius[i]);
    // The maps stop at kMaxHeight: a grain thrown far above the flow (or given so by an init
    // file) must not grow them without bound; above it, grains are not binned.
    const std::size_t nz = static_cast<std::size_t>(std::min(top, kMaxHeight) / bin_z_) + 1;
    if (nz * ny_ > grid_.size()) {
        grid_.resize(nz * ny_);
        centre_.resize(nz);
        grid_block_.resize(nz * ny_);
        centre_block_.resize(nz);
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
        BlockMoments& gb = thread_grid_block_[t];
        BlockMoments& cb = thread_centre_block_[t];
        g.resize(0);
        c.resize(0);
        gb.m.clear();
        cb.m.clear();
        g.resize(nz * ny_);
        c.resize(nz);
        gb.resize(nz * ny_);
        cb.resize(nz);
        for (std::size_t i = n * t / nt; i < n * (t + 1) / nt; ++i) {
            const double r = p.radius[i], m = p.mass[i];
            if (!(p.z[i] - r < kMaxHeight)) continue;      // above the maps (or not a number)
            const double vol = m * std::numbers::pi / 6.0; // density 6/pi
            const double vx = p.vx[i], vy = p.vy[i], vz = p.vz[i];
            const double in_band = sphere_slab_fraction(p.y[i], r, lo, hi);
            for_each_slab_share(p.z[i], r, bin_z_, nz, false, [&](std::size_t iz, double fz) {
                const double dz = p.z[i] - (static_cast<double>(iz) + 0.5) * bin_z_;
                const auto share = [&](BinSums& s, BlockMoments& b, std::size_t bin, double f,
                                       double dy) {
                    const double w = f * m;
                    s.volume[bin] += f * vol;
                    s.mass[bin] += w;
                    s.px[bin] += w * vx;
                    s.py[bin] += w * vy;
                    s.pz[bin] += w * vz;
                    b.add(bin, w, dy, dz, vx, vy, vz);
                };
                if (in_band > 0.0) share(c, cb, iz, fz * in_band, p.y[i] - mid);
                for_each_slab_share(
                    p.y[i], r, bin_y_, ny_, periodic_y, [&](std::size_t iy, double fy) {
                        // The offset from the bin's centre (the nearest
                        // image across a periodic seam).
                        double dy = p.y[i] - (static_cast<double>(iy) + 0.5) * bin_y_;
                        if (periodic_y) dy -= channel_.width * std::round(dy / channel_.width);
                        share(g, gb, iz * ny_ + iy, fz * fy, dy);
                    });
            });
        }
    }
    if (contacts) {
        add_contacts(p, *contacts, nz);
        ++contact_samples_;
    }
    add_to_base_profile(p);
    for (int t = 0; t < threads_; ++t) {
        grid_.add(thread_grid_[t]);
        centre_.add(thread_centre_[t]);
        grid_block_.add(thread_grid_block_[t]);
        centre_block_.add(thread_centre_block_[t]);
    }
    ++samples_;
    if (++block_seen_ == block_samples_) {
        fold(grid_block_, grid_, bin_y_, bin_z_);
        fold(centre_block_, centre_, hi - lo, bin_z_);
        std::fill(grid_block_.m.begin(), grid_block_.m.end(), 0.0);
        std::fill(centre_block_.m.begin(), centre_block_.m.end(), 0.0);
        block_seen_ = 0;
    }
}

// Into the threads' sums of this sample, before add_sample adds them up.
void FieldAccumulator::add_contacts(const core::Particles& p,
                                    const std::vector<core::ContactForce>& contacts,
                                    std::size_t nz) {
    const double width = channel_.width, mid = 0.5 * width;
    const double lo = std::max(0.0, mid - kProfileHalfBand),
                 hi = std::min(width, mid + kProfileHalfBand);
    const bool periodic_y = channel_.periodic_y;
    const std::size_t n = contacts.size();
#pragma omp parallel num_threads(threads_)
    {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        BinSums& g = thread_grid_[t];
        BinSums& c = thread_centre_[t];
        std::vector<double>& cuts = thread_cuts_[t];
        // The band's edges are cut lines too (across a periodic seam, their images near each
        // branch; between walls, the same two for every branch).
        std::vector<double> band_edges{lo, hi};
        for (std::size_t k = n * t / nt; k < n * (t + 1) / nt; ++k) {
            const core::ContactForce& q = contacts[k];
            const double y0 = p.y[q.i], z0 = p.z[q.i];
            const core::Vec3 f = q.force, l = q.branch;
            // Beyond the maps (or not a number): left out, as the grain is.
            if (!(z0 < kMaxHeight && z0 + l.z < kMaxHeight)) continue;
            const std::array<double, kStressComponents> s{-f.x * l.x, -f.y * l.y, -f.z * l.z,
                                                          -f.x * l.y, -f.x * l.z, -f.y * l.z,
                                                          -f.y * l.x, -f.z * l.x, -f.z * l.y};
            if (periodic_y) {
                band_edges.clear();
                const double a = std::min(y0, y0 + l.y), b = std::max(y0, y0 + l.y);
                for (double m = std::floor(a / width); m * width <= b; m += 1.0) {
                    band_edges.push_back(lo + m * width);
                    band_edges.push_back(hi + m * width);
                }
            }
            for_each_segment_piece(
                y0, z0, l.y, l.z, bin_y_, bin_z_, band_edges, cuts,
                [&](double y, double z, double fraction) {
                    if (periodic_y) y -= width * std::floor(y / width);
                    const auto row = static_cast<std::size_t>(
                        std::clamp(std::floor(z / bin_z_), 0.0, static_cast<double>(nz - 1)));
                    const auto column = static_cast<std::size_t>(
                        std::clamp(std::floor(y / bin_y_), 0.0, static_cast<double>(ny_ - 1)));
                    const bool in_band = y >= lo && y <= hi;
                    for (std::size_t a = 0; a < kStressComponents; ++a) {
                        g.contact[a][row * ny_ + column] += fraction * s[a];
                        if (in_band) c.contact[a][row] += fraction * s[a];
                    }
                });
        }
    } // the threads' sums are added with the grains' (add_sample)
    // The side walls' load by the contact point's height (few contacts: one pass).
    for (auto& w : walls_)
        if (w.size() < nz) w.resize(nz, 0.0);
    for (const core::ContactForce& q : contacts) {
        if (q.j != core::ContactForce::kLeftWall && q.j != core::ContactForce::kRightWall) continue;
        const double z = p.z[q.i] + q.branch.z;
        if (!(z < kMaxHeight)) continue;
        const auto row = static_cast<std::size_t>(
            std::clamp(std::floor(z / bin_z_), 0.0, static_cast<double>(nz - 1)));
        // What the grains exert on the wall: minus the force on the grain.
        walls_[0][row] -= q.force.x;
        walls_[1][row] -= q.force.z;
        walls_[2][row] += q.j == core::ContactForce::kLeftWall ? q.force.y : -q.force.y;
    }
}

void FieldAccumulator::reset() {
    grid_ = {};
    centre_ = {};
    grid_block_ = {};
    centre_block_ = {};
    walls_ = {};
    samples_ = contact_samples_ = block_seen_ = base_samples_ = 0;
    base_.assign(base_bins_);
}

FieldAccumulator::State FieldAccumulator::state() const {
    State s;
    s.samples = samples_;
    s.contact_samples = contact_samples_;
    s.grid = grid_;
    s.centre = centre_;
    s.block_samples_seen = block_seen_;
    s.grid_block = grid_block_;
    s.centre_block = centre_block_;
    s.walls = walls_;
    s.base_samples = base_samples_;
    s.base = base_;
    return s;
}

void FieldAccumulator::restore(State s) {
    if (!s.grid.consistent() || !s.centre.consistent() || s.grid.size() % ny_ != 0 ||
        s.centre.size() != s.grid.size() / ny_ || s.grid_block.size() != s.grid.size() ||
        s.grid_block.m.size() % BlockMoments::kPerBin != 0 ||
        s.centre_block.size() != s.centre.size() ||
        s.centre_block.m.size() % BlockMoments::kPerBin != 0 ||
        s.block_samples_seen >= block_samples_ || s.contact_samples > s.samples ||
        s.walls[1].size() != s.walls[0].size() || s.walls[2].size() != s.walls[0].size() ||
        s.walls[0].size() > s.centre.size() || s.base_samples > s.samples)
        throw std::invalid_argument("field sums do not fit the grid");
    if (s.base_samples == 0) // a checkpoint without the basal profile: it starts now
        s.base.assign(base_bins_);
    else if (!s.base.fits(base_bins_))
        throw std::invalid_argument("basal profile sums do not fit its bins");
    base_samples_ = s.base_samples;
    base_ = std::move(s.base);
    samples_ = s.samples;
    contact_samples_ = s.contact_samples;
    grid_ = std::move(s.grid);
    centre_ = std::move(s.centre);
    block_seen_ = s.block_samples_seen;
    grid_block_ = std::move(s.grid_block);
    centre_block_ = std::move(s.centre_block);
    walls_ = std::move(s.walls);
}

BinAverages FieldAccumulator::average(const BinSums& closed, const BlockMoments& open,
                                      double span_y, const std::vector<double>& bin_volume) const {
    BinAverages a;
    const std::size_t bins = closed.size();
    for (auto* v : {&a.nu, &a.vx, &a.vy, &a.vz, &a.T}) v->assign(bins, 0.0);
    if (samples_ == 0) return a;
    // The open block's residuals count as well (not folded into the state: the block goes on).
    BinSums s = closed;
    if (block_seen_ > 0) fold(open, s, span_y, bin_z_);
    for (std::size_t b = 0; b < bins; ++b) {
        a.nu[b] = s.volume[b] / (bin_volume[b] * static_cast<double>(samples_));
        if (s.mass[b] <= 0.0) continue;
        const double inv = 1.0 / s.mass[b];
        a.vx[b] = s.px[b] * inv;
        a.vy[b] = s.py[b] * inv;
        a.vz[b] = s.pz[b] * inv;
        if (s.dof[b] > 0.0)
            a.T[b] = (s.kinetic[0][b] + s.kinetic[1][b] + s.kinetic[2][b]) / (3.0 * s.dof[b]);
    }
    if (contact_samples_ != samples_) return a; // some samples without their contacts
    for (std::size_t k = 0; k < kKineticComponents; ++k) {
        auto& kinetic = a.stress_kinetic[k];
        kinetic.assign(bins, 0.0);
        // The bin's mass per volume times <v'_a v'_b> (per unit of mass, as T is).
        for (std::size_t b = 0; b < bins; ++b)
            if (s.dof[b] > 0.0)
                kinetic[b] = s.mass[b] / (bin_volume[b] * static_cast<double>(samples_)) *
                             s.kinetic[k][b] / s.dof[b];
    }
    for (std::size_t k = 0; k < kStressComponents; ++k) {
        const auto& kinetic = a.stress_kinetic[analysis::kinetic_component(k)];
        auto& total = a.stress[k];
        total.assign(bins, 0.0);
        for (std::size_t b = 0; b < bins; ++b)
            total[b] =
                kinetic[b] + s.contact[k][b] / (bin_volume[b] * static_cast<double>(samples_));
    }
    return a;
}

FieldMaps FieldAccumulator::maps() const {
    FieldMaps m;
    m.ny = ny_;
    m.nz = grid_.size() / ny_;
    m.bin_y = bin_y_;
    m.bin_z = bin_z_;
    m.periodic_y = channel_.periodic_y;
    m.bins = average(grid_, grid_block_, bin_y_,
                     std::vector<double>(grid_.size(), channel_.length * bin_y_ * bin_z_));
    return m;
}

Profile FieldAccumulator::profile() const {
    Profile pr;
    pr.bin = bin_z_;
    const double mid = 0.5 * channel_.width;
    pr.band_lo = std::max(0.0, mid - kProfileHalfBand);
    pr.band_hi = std::min(channel_.width, mid + kProfileHalfBand);
    pr.bins = average(
        centre_, centre_block_, pr.band_hi - pr.band_lo,
        std::vector<double>(centre_.size(), channel_.length * (pr.band_hi - pr.band_lo) * bin_z_));
    return pr;
}

Profile FieldAccumulator::base_profile() const {
    Profile pr;
    pr.bin = kBaseProfileBin;
    pr.band_lo = base_band_lo();
    pr.band_hi = base_band_hi();
    const std::size_t nb = base_bins_;
    pr.bins.nu.assign(nb, 0.0);
    pr.bins.vx.assign(nb, 0.0);
    if (base_samples_ == 0) return pr;
    const double volume = channel_.length * (pr.band_hi - pr.band_lo) * kBaseProfileBin *
                          static_cast<double>(base_samples_);
    for (std::size_t k = 0; k < nb; ++k) {
        pr.bins.nu[k] = base_.volume[k] / volume;
        if (base_.mass[k] > 0.0) pr.bins.vx[k] = base_.px[k] / base_.mass[k];
    }
    return pr;
}

} // namespace chuteflow::measure

namespace chuteflow::measure {

WallProfile FieldAccumulator::wall_profile() const {
    WallProfile w;
    w.bin = bin_z_;
    if (samples_ == 0 || contact_samples_ != samples_) return w;
    const double per = 1.0 / (bin_z_ * static_cast<double>(samples_));
    for (auto [to, from] :
         {std::pair{&w.fx, &walls_[0]}, {&w.fz, &walls_[1]}, {&w.normal, &walls_[2]}}) {
        to->assign(centre_.size(), 0.0);
        for (std::size_t k = 0; k < from->size(); ++k) (*to)[k] = (*from)[k] * per;
    }
    return w;
}

} // namespace chuteflow::measure

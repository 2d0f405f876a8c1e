#include "measure/timeseries_observer.hpp"

#include "analysis/regime.hpp"
#include "analysis/statistics.hpp"
#include "measure/coarse_graining.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace chuteflow::measure {

namespace {
// This instant's x-averaged volume fraction in bins of kCoreMapBin (each grain's exact
// sphere overlap), up to the height below which 99.9 % of the grains lie (a gas's few grains
// high above would make it tall; they hold no dense core).
analysis::FieldMaps instant_volume_fraction(const core::Particles& p, const core::Channel& c) {
    analysis::FieldMaps m;
    m.periodic_y = c.periodic_y;
    m.ny = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(c.width / kCoreMapBin)));
    m.bin_y = c.width / static_cast<double>(m.ny);
    m.bin_z = kCoreMapBin;
    std::vector<double> z(p.z.begin(), p.z.begin() + static_cast<long>(p.size()));
    const auto cut = z.begin() + static_cast<long>(0.999 * static_cast<double>(z.size() - 1));
    std::nth_element(z.begin(), cut, z.end());
    const double top = std::isfinite(*cut) ? std::max(*cut, 0.0) + 1.0 : 1.0;
    m.nz = static_cast<std::size_t>(top / kCoreMapBin) + 1;
    m.bins.nu.assign(m.ny * m.nz, 0.0);
    const double cell = c.length * m.bin_y * m.bin_z;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        if (!(p.z[i] - r < top)) continue;
        const double vol = p.mass[i] * std::numbers::pi / 6.0 / cell; // density 6/pi
        for_each_slab_share(p.z[i], r, m.bin_z, m.nz, false, [&](std::size_t iz, double fz) {
            for_each_slab_share(
                p.y[i], r, m.bin_y, m.ny, c.periodic_y,
                [&](std::size_t iy, double fy) { m.bins.nu[iz * m.ny + iy] += vol * fz * fy; });
        });
    }
    return m;
}
} // namespace

TimeseriesRow sample_state(const core::Particles& p, const core::Channel& channel, double t) {
    TimeseriesRow row;
    row.t = t;
    double m_total = 0, px = 0, mz = 0, my = 0, ke = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double m = p.mass[i];
        m_total += m;
        px += m * p.vx[i];
        mz += m * p.z[i];
        my += m * p.y[i];
        const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
        const double w2 = p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i];
        ke += 0.5 * m * v2 + 0.5 * w2 / p.inv_inertia[i];
    }
    row.vx_mean = px / m_total;
    row.kinetic_energy = ke;
    row.com_z = mz / m_total;
    row.com_y = my / m_total;
    row.median_z = analysis::weighted_median(p.z, p.mass);
    const analysis::DenseCore core =
        p.size() ? analysis::find_dense_core(instant_volume_fraction(p, channel))
                 : analysis::DenseCore{};
    row.core_y = core.found ? core.y : row.com_y;
    return row;
}

TimeseriesObserver::TimeseriesObserver(const core::Channel& channel, std::uint64_t sample_every,
                                       Sink sink)
    : channel_(channel), every_(sample_every == 0 ? 1 : sample_every), sink_(std::move(sink)) {}

void TimeseriesObserver::sample_now(const core::StepView& view) {
    TimeseriesRow row = sample_state(view.particles, channel_, view.time);
    row.boundary = view.step_boundary_forces;
    sink_(row);
}

void TimeseriesObserver::on_step(const core::StepView& view) {
    partial_.sum += view.step_boundary_forces;
    ++partial_.steps;
    if (!reads_grains(view.step)) return;
    TimeseriesRow row = sample_state(view.particles, channel_, view.time);
    const double inv = 1.0 / static_cast<double>(partial_.steps);
    row.boundary = inv * partial_.sum;
    sink_(row);
    partial_ = {};
}

} // namespace chuteflow::measure

#include "measure/timeseries_observer.hpp"

#include "analysis/statistics.hpp"

#include <utility>

namespace chuteflow::measure {

TimeseriesRow sample_state(const core::Particles& p, double t) {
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
    return row;
}

TimeseriesObserver::TimeseriesObserver(std::uint64_t sample_every, Sink sink)
    : every_(sample_every == 0 ? 1 : sample_every), sink_(std::move(sink)) {}

void TimeseriesObserver::sample_now(const core::StepView& view) {
    TimeseriesRow row = sample_state(view.particles, view.time);
    row.boundary = view.step_boundary_forces;
    sink_(row);
}

void TimeseriesObserver::on_step(const core::StepView& view) {
    partial_.sum += view.step_boundary_forces;
    ++partial_.steps;
    if (!reads_grains(view.step)) return;
    TimeseriesRow row = sample_state(view.particles, view.time);
    const double inv = 1.0 / static_cast<double>(partial_.steps);
    row.boundary = inv * partial_.sum;
    sink_(row);
    partial_ = {};
}

} // namespace chuteflow::measure

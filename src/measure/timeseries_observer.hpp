#pragma once
// Samples the bulk state every `sample_every` steps: the rows of timeseries.csv.
#include "core/channel.hpp"
#include "core/observer.hpp"
#include "core/particles.hpp"

#include <cstdint>
#include <functional>

namespace chuteflow::measure {

struct TimeseriesRow {
    double t = 0;
    double vx_mean = 0;        // mass-averaged streamwise velocity
    double kinetic_energy = 0; // translational + rotational (mgD)
    double com_z = 0;          // centre-of-mass height
    double median_z = 0;       // mass-weighted median height
    double com_y = 0;          // lateral centre of mass (asymmetric cores)
    // The lateral position of the dense core at t (analysis::find_dense_core on this instant's
    // x-averaged volume fraction in bins of kCoreMapBin), or com_y when no bin is dense: the
    // core's swing, which the gas dilutes in com_y.
    double core_y = 0;
    // Forces of the grains on the base and on both side walls, averaged over the interval
    // that ends at t (instantaneous at t = 0).
    core::BoundaryForces boundary;
};

inline constexpr double kCoreMapBin = 1.0; // D

// The instantaneous part of a row (everything but the boundary forces).
TimeseriesRow sample_state(const core::Particles& p, const core::Channel& channel, double t);

class TimeseriesObserver : public core::Observer {
public:
    using Sink = std::function<void(const TimeseriesRow&)>;
    TimeseriesObserver(const core::Channel& channel, std::uint64_t sample_every, Sink sink);

    // Emits the row of the state shown (used at t = 0, with its instantaneous forces).
    void sample_now(const core::StepView& view);
    void on_step(const core::StepView& view) override;
    bool reads_grains(std::uint64_t step) const override { return step % every_ == 0; }

    // The boundary forces summed over the steps of the interval in progress: with the
    // engine's state, what a checkpoint taken between two samples must hold.
    struct Partial {
        core::BoundaryForces sum{};
        std::uint64_t steps = 0;
    };
    Partial partial() const { return partial_; }
    void restore(const Partial& p) { partial_ = p; }

private:
    core::Channel channel_;
    std::uint64_t every_;
    Sink sink_;
    Partial partial_;
};

} // namespace chuteflow::measure
